#include "basin/optimizers/nlopt_optimizer.hpp"

#include <cmath>
#include <stdexcept>

#include <nlopt.hpp>

namespace basin::opt {

namespace {

nlopt::algorithm to_nlopt(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kCrs2Lm: return nlopt::GN_CRS2_LM;
    case NloptAlgorithm::kIsres: return nlopt::GN_ISRES;
    case NloptAlgorithm::kEsch: return nlopt::GN_ESCH;
    case NloptAlgorithm::kDirectL: return nlopt::GN_DIRECT_L;
    case NloptAlgorithm::kMlslLds: return nlopt::G_MLSL_LDS;
    case NloptAlgorithm::kBobyqa: return nlopt::LN_BOBYQA;
    case NloptAlgorithm::kNelderMead: return nlopt::LN_NELDERMEAD;
    case NloptAlgorithm::kSbplx: return nlopt::LN_SBPLX;
    case NloptAlgorithm::kLbfgs: return nlopt::LD_LBFGS;
  }
  throw std::invalid_argument("unknown NLopt algorithm");
}

bool is_global(NloptAlgorithm a) {
  return a == NloptAlgorithm::kCrs2Lm || a == NloptAlgorithm::kIsres || a == NloptAlgorithm::kEsch ||
         a == NloptAlgorithm::kDirectL || a == NloptAlgorithm::kMlslLds;
}

bool needs_gradient(NloptAlgorithm a) { return a == NloptAlgorithm::kLbfgs; }

struct Context {
  EvaluationCounter* counter;
  Result* result;
  std::int64_t iteration = 0;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<Context*>(data);
  EvaluationCounter& counter = *ctx->counter;
  if (counter.exhausted()) throw nlopt::forced_stop();
  const Eigen::Map<const Eigen::VectorXd> xv(x, n);
  const double before = counter.best_value();
  double f;
  if (grad) {
    Eigen::VectorXd g(n);
    if (!counter.value_and_gradient(xv, f, g)) g.setZero();
    Eigen::Map<Eigen::VectorXd>(grad, n) = g;
  } else {
    f = counter.value(xv);
  }
  ++ctx->iteration;
  if (counter.best_value() < before || ctx->iteration == 1)
    ctx->result->trace.push_back({ctx->iteration, counter.evaluations(), counter.best_value(), f, 0.0, counter.elapsed()});
  // NLopt's methods compare values; a huge finite number keeps them sane where f = +inf.
  return std::isfinite(f) ? f : 1e300;
}

}  // namespace

NloptAlgorithm nlopt_algorithm_from_name(const std::string& name) {
  for (NloptAlgorithm a : {NloptAlgorithm::kCrs2Lm, NloptAlgorithm::kIsres, NloptAlgorithm::kEsch, NloptAlgorithm::kDirectL,
                           NloptAlgorithm::kMlslLds, NloptAlgorithm::kBobyqa, NloptAlgorithm::kNelderMead,
                           NloptAlgorithm::kSbplx, NloptAlgorithm::kLbfgs})
    if (nlopt_algorithm_name(a) == name) return a;
  throw std::invalid_argument("unknown NLopt algorithm '" + name +
                              "' (known: crs2, isres, esch, direct, mlsl, bobyqa, neldermead, sbplx, lbfgs)");
}

std::string nlopt_algorithm_name(NloptAlgorithm a) {
  switch (a) {
    case NloptAlgorithm::kCrs2Lm: return "crs2";
    case NloptAlgorithm::kIsres: return "isres";
    case NloptAlgorithm::kEsch: return "esch";
    case NloptAlgorithm::kDirectL: return "direct";
    case NloptAlgorithm::kMlslLds: return "mlsl";
    case NloptAlgorithm::kBobyqa: return "bobyqa";
    case NloptAlgorithm::kNelderMead: return "neldermead";
    case NloptAlgorithm::kSbplx: return "sbplx";
    case NloptAlgorithm::kLbfgs: return "lbfgs";
  }
  return "unknown";
}

void NloptOptions::validate() const {
  if (max_evaluations <= 0) throw std::invalid_argument("nlopt: max_evaluations must be > 0, got " + std::to_string(max_evaluations));
  if (max_time_s < 0) throw std::invalid_argument("nlopt: max_time_s must be >= 0");
  if (ftol_rel < 0 || xtol_rel < 0 || local_ftol_rel < 0 || local_xtol_rel < 0)
    throw std::invalid_argument("nlopt: tolerances must be >= 0");
  if (population < 0) throw std::invalid_argument("nlopt: population must be >= 0, got " + std::to_string(population));
  if (is_global(local_algorithm)) throw std::invalid_argument("nlopt: MLSL's local algorithm must be a local one");
}

Result minimize_nlopt(const Problem& problem, const Eigen::VectorXd& x0, const NloptOptions& options) {
  options.validate();
  const int n = problem.dimension();
  if (x0.size() != n) throw std::invalid_argument("nlopt: x0 has size " + std::to_string(x0.size()) + ", problem dimension " + std::to_string(n));
  const Bounds bounds = problem.bounds();
  if (is_global(options.algorithm) && !bounds.all_finite())
    throw std::invalid_argument("nlopt: " + nlopt_algorithm_name(options.algorithm) + " needs finite bounds on every variable");
  if ((needs_gradient(options.algorithm) || (options.algorithm == NloptAlgorithm::kMlslLds && needs_gradient(options.local_algorithm))) &&
      !problem.has_gradient())
    throw std::invalid_argument("nlopt: a gradient-based method needs a problem with a gradient");

  Result res;
  res.optimizer = nlopt_algorithm_name(options.algorithm);
  EvaluationCounter counter(problem, options.max_evaluations);
  Context ctx{&counter, &res};

  nlopt::srand(options.seed);
  nlopt::opt opt(to_nlopt(options.algorithm), static_cast<unsigned>(n));
  std::vector<double> lo(bounds.lower.data(), bounds.lower.data() + n), hi(bounds.upper.data(), bounds.upper.data() + n);
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_min_objective(objective, &ctx);
  // One evaluation of the budget is the start point's (the initial cost); NLopt gets the rest.
  if (options.max_evaluations < 2) throw std::invalid_argument("nlopt: max_evaluations must be >= 2");
  opt.set_maxeval(static_cast<int>(std::min<std::int64_t>(options.max_evaluations - 1, 2000000000)));
  if (options.max_time_s > 0) opt.set_maxtime(options.max_time_s);
  if (options.ftol_rel > 0) opt.set_ftol_rel(options.ftol_rel);
  if (options.xtol_rel > 0) opt.set_xtol_rel(options.xtol_rel);
  if (options.population > 0) opt.set_population(static_cast<unsigned>(options.population));
  if (options.algorithm == NloptAlgorithm::kMlslLds) {
    nlopt::opt local(to_nlopt(options.local_algorithm), static_cast<unsigned>(n));
    local.set_ftol_rel(options.local_ftol_rel);
    local.set_xtol_rel(options.local_xtol_rel);
    opt.set_local_optimizer(local);
  }

  std::vector<double> x(x0.data(), x0.data() + n);
  for (int i = 0; i < n; ++i) x[i] = std::min(std::max(x[i], lo[i]), hi[i]);
  res.initial_cost = counter.value(Eigen::Map<Eigen::VectorXd>(x.data(), n));
  double f = 0;
  nlopt::result code = nlopt::FAILURE;
  try {
    code = opt.optimize(x, f);
  } catch (const nlopt::forced_stop&) {
    code = nlopt::FORCED_STOP;
  } catch (const nlopt::roundoff_limited&) {
    code = nlopt::ROUNDOFF_LIMITED;
  } catch (const std::exception& e) {
    res.message = std::string("NLopt failed: ") + e.what();
    code = nlopt::FAILURE;
  }
  switch (code) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED: res.termination = Termination::kConverged; break;
    case nlopt::MAXEVAL_REACHED: res.termination = Termination::kBudgetExhausted; break;
    case nlopt::MAXTIME_REACHED: res.termination = Termination::kTimeLimit; break;
    case nlopt::ROUNDOFF_LIMITED: res.termination = Termination::kNoProgress; break;
    case nlopt::FORCED_STOP:
      res.termination = counter.exhausted() ? Termination::kBudgetExhausted : Termination::kFailure;
      break;
    default: res.termination = Termination::kFailure; break;
  }
  if (res.message.empty()) res.message = std::string("NLopt return code ") + std::to_string(static_cast<int>(code));
  res.x = counter.best_x();
  res.final_cost = counter.best_value();
  res.evaluations = counter.evaluations();
  res.gradient_evaluations = counter.gradient_evaluations();
  res.wall_s = counter.elapsed();
  res.trace.push_back({ctx.iteration, counter.evaluations(), counter.best_value(), f, 0.0, counter.elapsed()});
  return res;
}

}  // namespace basin::opt

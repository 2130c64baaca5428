#include "basin/optimizers/ceres_optimizer.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <ceres/ceres.h>

namespace basin::opt {

void CeresOptions::validate() const {
  if (max_iterations < 1) throw std::invalid_argument("ceres: max_iterations must be >= 1, got " + std::to_string(max_iterations));
  if (lbfgs_rank < 1) throw std::invalid_argument("ceres: lbfgs_rank must be >= 1, got " + std::to_string(lbfgs_rank));
  if (!(function_tolerance >= 0) || !(gradient_tolerance >= 0) || !(parameter_tolerance >= 0))
    throw std::invalid_argument("ceres: tolerances must be >= 0");
  if (!(max_time_s >= 0)) throw std::invalid_argument("ceres: max_time_s must be >= 0");
}

namespace {

/// x(y) and dx/dy for one variable with bounds [l, u] (see the header).
struct BoundMap {
  double l, u;
  void to_x(double y, double& x, double& dxdy) const {
    const bool fl = std::isfinite(l), fu = std::isfinite(u);
    if (fl && fu) {
      const double m = 0.5 * (l + u), r = 0.5 * (u - l);
      x = m + r * std::sin(y);
      dxdy = r * std::cos(y);
    } else if (fl) {
      const double s = std::sqrt(1.0 + y * y);
      x = l + (s - 1.0);
      dxdy = y / s;
    } else if (fu) {
      const double s = std::sqrt(1.0 + y * y);
      x = u - (s - 1.0);
      dxdy = -y / s;
    } else {
      x = y;
      dxdy = 1.0;
    }
  }
  double to_y(double x) const {
    const bool fl = std::isfinite(l), fu = std::isfinite(u);
    if (fl && fu) {
      const double m = 0.5 * (l + u), r = 0.5 * (u - l);
      if (r == 0) return 0.0;
      // Start strictly inside: at the bound the derivative r cos(y) vanishes.
      const double s = std::max(-1.0 + 1e-9, std::min(1.0 - 1e-9, (x - m) / r));
      return std::asin(s);
    }
    if (fl) {
      const double d = std::max(x - l, 1e-9) + 1.0;
      return std::sqrt(d * d - 1.0);
    }
    if (fu) {
      const double d = std::max(u - x, 1e-9) + 1.0;
      return std::sqrt(d * d - 1.0);
    }
    return x;
  }
};

class Function final : public ceres::FirstOrderFunction {
 public:
  Function(EvaluationCounter& counter, std::vector<BoundMap> maps) : counter_(counter), maps_(std::move(maps)) {}
  int NumParameters() const override { return static_cast<int>(maps_.size()); }
  bool Evaluate(const double* y, double* cost, double* gradient) const override {
    const int n = NumParameters();
    Eigen::VectorXd x(n), dxdy(n);
    for (int i = 0; i < n; ++i) maps_[i].to_x(y[i], x[i], dxdy[i]);
    if (gradient == nullptr) {
      if (counter_.exhausted()) return false;
      *cost = counter_.value(x);
      return std::isfinite(*cost);
    }
    Eigen::VectorXd g(n);
    double f;
    if (!counter_.value_and_gradient(x, f, g)) return false;
    *cost = f;
    for (int i = 0; i < n; ++i) gradient[i] = g[i] * dxdy[i];
    return true;
  }
  Eigen::VectorXd to_x(const double* y) const {
    Eigen::VectorXd x(NumParameters());
    double d;
    for (int i = 0; i < NumParameters(); ++i) maps_[i].to_x(y[i], x[i], d);
    return x;
  }

 private:
  EvaluationCounter& counter_;
  std::vector<BoundMap> maps_;
};

class Callback final : public ceres::IterationCallback {
 public:
  Callback(EvaluationCounter& counter, Result& result) : counter_(counter), result_(result) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    result_.trace.push_back({s.iteration, counter_.evaluations(), counter_.best_value(), s.cost, s.gradient_max_norm,
                             counter_.elapsed()});
    if (counter_.exhausted()) {
      stopped_for_budget_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool stopped_for_budget() const { return stopped_for_budget_; }

 private:
  EvaluationCounter& counter_;
  Result& result_;
  bool stopped_for_budget_ = false;
};

}  // namespace

Result minimize_ceres(const Problem& problem, const Eigen::VectorXd& x0, const CeresOptions& options) {
  options.validate();
  const int n = problem.dimension();
  if (x0.size() != n) throw std::invalid_argument("ceres: x0 has size " + std::to_string(x0.size()) + ", problem dimension " + std::to_string(n));
  if (!problem.has_gradient()) throw std::invalid_argument("ceres: problem '" + problem.name() + "' has no gradient");
  const Bounds bounds = problem.bounds();
  std::vector<BoundMap> maps(n);
  std::vector<double> y(n);
  for (int i = 0; i < n; ++i) {
    maps[i] = {bounds.lower[i], bounds.upper[i]};
    y[i] = maps[i].to_y(std::min(std::max(x0[i], bounds.lower[i]), bounds.upper[i]));
  }

  Result res;
  res.optimizer = "ceres";
  EvaluationCounter counter(problem, options.max_evaluations);
  auto* function = new Function(counter, maps);  // owned by the GradientProblem
  const Eigen::VectorXd x_start = function->to_x(y.data());
  ceres::GradientProblem gradient_problem(function);
  Callback callback(counter, res);

  ceres::GradientProblemSolver::Options solver_options;
  solver_options.line_search_direction_type = ceres::LBFGS;
  solver_options.max_lbfgs_rank = options.lbfgs_rank;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  if (options.max_time_s > 0) solver_options.max_solver_time_in_seconds = options.max_time_s;
  solver_options.logging_type = ceres::SILENT;
  solver_options.callbacks.push_back(&callback);

  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(solver_options, gradient_problem, y.data(), &summary);

  switch (summary.termination_type) {
    case ceres::CONVERGENCE: res.termination = Termination::kConverged; break;
    case ceres::NO_CONVERGENCE:
      res.termination = counter.exhausted() ? Termination::kBudgetExhausted
                        : summary.iterations.size() > static_cast<std::size_t>(options.max_iterations) ? Termination::kMaxIterations
                        : (options.max_time_s > 0 && summary.total_time_in_seconds >= options.max_time_s) ? Termination::kTimeLimit
                                                                                                             : Termination::kMaxIterations;
      break;
    case ceres::USER_SUCCESS: res.termination = Termination::kBudgetExhausted; break;
    default: res.termination = counter.exhausted() ? Termination::kBudgetExhausted : Termination::kNoProgress; break;
  }
  res.message = summary.message;
  res.initial_cost = summary.initial_cost;  // Ceres' own (charged) evaluation of the start
  res.x = counter.best_x().size() ? counter.best_x() : x_start;
  res.final_cost = counter.best_value();
  res.evaluations = counter.evaluations();
  res.gradient_evaluations = counter.gradient_evaluations();
  res.wall_s = counter.elapsed();
  return res;
}

}  // namespace basin::opt

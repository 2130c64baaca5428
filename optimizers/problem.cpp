#include "basin/optimizers/problem.hpp"

#include <cmath>
#include <ostream>
#include <stdexcept>

#include "basin/optimizers/result.hpp"

namespace basin::opt {

double Problem::value_and_gradient(const Eigen::VectorXd&, Eigen::VectorXd&) const {
  throw std::logic_error("problem '" + name() + "' has no gradient");
}

BoxedProblem::BoxedProblem(const Problem& problem, const Bounds& box) : problem_(problem) {
  const Bounds b = problem.bounds();
  const int n = problem.dimension();
  if (box.lower.size() != n || box.upper.size() != n)
    throw std::invalid_argument("boxed problem: a box of size " + std::to_string(box.lower.size()) + " for dimension " +
                                std::to_string(n));
  bounds_.lower = b.lower.cwiseMax(box.lower);
  bounds_.upper = b.upper.cwiseMin(box.upper);
  for (int i = 0; i < n; ++i)
    if (!(bounds_.lower[i] <= bounds_.upper[i]))
      throw std::invalid_argument("boxed problem: variable " + std::to_string(i) + ": the box [" +
                                  std::to_string(box.lower[i]) + ", " + std::to_string(box.upper[i]) +
                                  "] misses the bounds [" + std::to_string(b.lower[i]) + ", " + std::to_string(b.upper[i]) + "]");
}

EvaluationCounter::EvaluationCounter(const Problem& problem, std::int64_t budget)
    : problem_(problem), dimension_(problem.dimension()), budget_(budget), start_(std::chrono::steady_clock::now()) {
  if (dimension_ <= 0) throw std::invalid_argument("problem '" + problem.name() + "' has dimension " + std::to_string(dimension_));
}

std::int64_t EvaluationCounter::remaining() const {
  if (budget_ <= 0) return std::numeric_limits<std::int64_t>::max();
  return budget_ > evaluations_ ? budget_ - evaluations_ : 0;
}

void EvaluationCounter::observe(const Eigen::VectorXd& x, double f) {
  if (f < best_value_ || best_x_.size() == 0) {
    if (f < best_value_) best_value_ = f;
    best_x_ = x;
  }
}

double EvaluationCounter::value(const Eigen::VectorXd& x) {
  if (x.size() != dimension_)
    throw std::invalid_argument("point of size " + std::to_string(x.size()) + " for a problem of dimension " + std::to_string(dimension_));
  if (exhausted()) return kInfinity;
  ++evaluations_;
  double f = problem_.value(x);
  if (std::isnan(f) || f == -kInfinity) f = kInfinity;
  observe(x, f);
  return f;
}

bool EvaluationCounter::value_and_gradient(const Eigen::VectorXd& x, double& f, Eigen::VectorXd& gradient) {
  if (x.size() != dimension_)
    throw std::invalid_argument("point of size " + std::to_string(x.size()) + " for a problem of dimension " + std::to_string(dimension_));
  if (exhausted()) return false;
  ++evaluations_;
  ++gradient_evaluations_;
  gradient.resize(dimension_);
  f = problem_.value_and_gradient(x, gradient);
  if (std::isnan(f) || f == -kInfinity) f = kInfinity;
  observe(x, f);
  return std::isfinite(f) && gradient.allFinite();
}

double EvaluationCounter::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

const char* to_string(Termination t) {
  switch (t) {
    case Termination::kConverged: return "converged";
    case Termination::kBudgetExhausted: return "budget_exhausted";
    case Termination::kMaxIterations: return "max_iterations";
    case Termination::kTimeLimit: return "time_limit";
    case Termination::kNoProgress: return "no_progress";
    case Termination::kFailure: return "failure";
  }
  return "unknown";
}

void write_trace_csv(std::ostream& out, const std::vector<TraceRow>& trace) {
  out << "iteration,evaluations,best,current,control,elapsed_s\n";
  out.precision(17);
  for (const TraceRow& r : trace)
    out << r.iteration << ',' << r.evaluations << ',' << r.best << ',' << r.current << ',' << r.control << ','
        << r.elapsed_s << '\n';
}

}  // namespace basin::opt

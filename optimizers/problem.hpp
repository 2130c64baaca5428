// basin/optimizers/problem.hpp — the one interface every optimiser in basin speaks.
//
// A Problem is a scalar objective f: R^n → R ∪ {+∞} to MINIMISE (basin's costs are
// negative log-likelihoods), with box bounds and, optionally, a gradient. It knows nothing
// of the optimiser; an optimiser knows nothing of grasps.
//
//   * value(x) returns +∞ for infeasible points or numerical trouble; it never throws for
//     those (STYLE.md: errors by kind).
//   * value_and_gradient(x, g) is defined when has_gradient(); it returns f(x) and fills g.
//   * bounds() may hold ±∞; NLopt's global methods need every bound finite and say so.
//
// Every optimiser is charged through an EvaluationCounter (pagmo's problem wrapper): it
// counts calls, enforces the evaluation budget exactly (a call past the budget is refused
// and not charged), and remembers the best point ever evaluated, so a Result's x is the
// best the optimiser actually saw. One value+gradient call is charged as one evaluation;
// wall time tells the rest. Every call an optimiser makes to the problem, the start
// point's included, goes through the counter.
//
// Conventions: x is an Eigen::VectorXd of problem.dimension(); wrong sizes throw
// std::invalid_argument at the boundary.
#pragma once

#include <chrono>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace basin::opt {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct Bounds {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  bool all_finite() const { return lower.allFinite() && upper.allFinite(); }
  /// x clamped into the box.
  Eigen::VectorXd clamp(const Eigen::VectorXd& x) const { return x.cwiseMax(lower).cwiseMin(upper); }
  bool contains(const Eigen::VectorXd& x) const {
    return (x.array() >= lower.array()).all() && (x.array() <= upper.array()).all();
  }
  static Bounds unbounded(int n) {
    return {Eigen::VectorXd::Constant(n, -kInfinity), Eigen::VectorXd::Constant(n, kInfinity)};
  }
};

class Problem {
 public:
  virtual ~Problem() = default;
  virtual int dimension() const = 0;
  virtual std::string name() const { return "problem"; }
  virtual Bounds bounds() const { return Bounds::unbounded(dimension()); }
  /// f(x); +∞ where undefined.
  virtual double value(const Eigen::VectorXd& x) const = 0;
  virtual bool has_gradient() const { return false; }
  /// f(x) and ∇f(x) into `gradient` (resized by the caller to dimension()). Only called
  /// when has_gradient(); the default throws std::logic_error.
  virtual double value_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const;
};

/// The same objective on a smaller box: bounds() is the intersection of the wrapped
/// problem's bounds and `box` (an empty intersection throws std::invalid_argument); value and
/// gradient are the wrapped problem's, unchanged (also outside the box). Used to run a
/// global method over a box around one candidate. Holds a reference: `problem` must outlive it.
class BoxedProblem final : public Problem {
 public:
  BoxedProblem(const Problem& problem, const Bounds& box);
  int dimension() const override { return problem_.dimension(); }
  std::string name() const override { return problem_.name(); }
  Bounds bounds() const override { return bounds_; }
  double value(const Eigen::VectorXd& x) const override { return problem_.value(x); }
  bool has_gradient() const override { return problem_.has_gradient(); }
  double value_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const override {
    return problem_.value_and_gradient(x, gradient);
  }

 private:
  const Problem& problem_;
  Bounds bounds_;
};

/// Charges an optimiser for its evaluations; see the header comment.
class EvaluationCounter {
 public:
  /// budget ≤ 0 means unlimited.
  EvaluationCounter(const Problem& problem, std::int64_t budget);

  const Problem& problem() const { return problem_; }
  int dimension() const { return dimension_; }
  std::int64_t budget() const { return budget_; }
  std::int64_t evaluations() const { return evaluations_; }
  std::int64_t gradient_evaluations() const { return gradient_evaluations_; }
  bool exhausted() const { return budget_ > 0 && evaluations_ >= budget_; }
  std::int64_t remaining() const;

  /// f(x), charged; returns +∞ without calling the problem once the budget is spent
  /// (check exhausted()). Non-finite values other than +∞ (NaN, −∞) are reported as +∞.
  double value(const Eigen::VectorXd& x);
  /// f(x) and ∇f(x), charged as one evaluation; false once the budget is spent.
  bool value_and_gradient(const Eigen::VectorXd& x, double& f, Eigen::VectorXd& gradient);

  double best_value() const { return best_value_; }
  const Eigen::VectorXd& best_x() const { return best_x_; }
  /// Seconds since construction.
  double elapsed() const;

 private:
  void observe(const Eigen::VectorXd& x, double f);

  const Problem& problem_;
  int dimension_;
  std::int64_t budget_;
  std::int64_t evaluations_ = 0;
  std::int64_t gradient_evaluations_ = 0;
  double best_value_ = kInfinity;
  Eigen::VectorXd best_x_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace basin::opt

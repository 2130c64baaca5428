// basin/optimizers/ceres_optimizer.hpp — Ceres' line-search LBFGS behind Problem/Result.
//
// Ceres' GradientProblemSolver does not handle bounds (FACTS.md), so bounded variables are
// reparametrised: for l < u, x = m + r sin(y) with m = (l + u)/2, r = (u − l)/2, so every
// y maps into [l, u] and the chain rule gives ∂f/∂y = r cos(y) ∂f/∂x; for one finite bound,
// x = l + (√(1 + y²) − 1) (or u − …); free variables pass through. The problem must supply
// its gradient (value_and_gradient); basin's grasp likelihood does so by the chain rule
// through the hand's kinematics (infer/likelihood.hpp, cost_and_gradient).
//
// The budget counts value and value+gradient calls alike; a call past it is refused (the
// solver sees a failed evaluation) and an iteration callback stops the solve, so the
// budget is never exceeded. Termination: CONVERGENCE → kConverged; NO_CONVERGENCE →
// kMaxIterations, or kBudgetExhausted when the budget was spent; USER_SUCCESS (the budget
// callback) → kBudgetExhausted; FAILURE → kFailure or kNoProgress. The solve is
// deterministic: the seed is recorded, not used.
//
// Rotations on the quaternion manifold (CeresOptions::rotation_offset = k ≥ 0). When
// x[k..k+3) is a rotation vector ω (rad; e.g. the grasp problem's wrist orientation about
// its reference pose, likelihood.hpp), Ceres works on the unit quaternion q = exp(ω) instead
// of on ω: the parameter block is z = (y_0..y_{k−1}, q_x, q_y, q_z, q_w, y_{k+3}..y_{n−1})
// of n + 1 numbers (quaternion in Eigen's memory order x, y, z, w), the manifold
// ceres::ProductManifold<R^k, ceres::EigenQuaternionManifold, R^{n−k−3}> with tangent size n
// (Plus on the quaternion, Ceres' convention: q ⊞ δ = (sin|δ| δ/|δ|, cos|δ|) ⊗ q, a turn by
// 2|δ| about δ applied on the left, δ ∈ R³), the y's the bound reparametrisation above. The map back is ω = log(q/|q|), the shorter of ±q, so
// |ω| ≤ π; its derivative ∂ω/∂z is taken by automatic differentiation (ceres::Jet<4>) and
// chained with the problem's gradient ∂f/∂ω: the problem's own gradient (analytic for the
// grasp likelihood), nothing numerical added. The rotation is not bounded by the map: the
// problem's bounds on ω are only the start's clamp, and a problem that returns +∞ outside
// its bounds (the grasp likelihood does) makes the line search back off there. Ceres
// headers stay in the .cpp; CeresObjective exposes the same objective for tests.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "basin/optimizers/problem.hpp"
#include "basin/optimizers/result.hpp"

namespace basin::opt {

struct CeresOptions {
  std::uint64_t seed = 1;              ///< unused by LBFGS; kept so every optimiser takes one
  int max_iterations = 100;
  std::int64_t max_evaluations = 0;    ///< ≤ 0 = unlimited
  int lbfgs_rank = 20;
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-10;
  double max_time_s = 0.0;             ///< 0 = no limit
  /// ≥ 0: x[rotation_offset..+3) is a rotation vector, solved on the quaternion manifold
  /// (see the header comment); −1: every variable through the bound reparametrisation.
  int rotation_offset = -1;
  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

/// The objective minimize_ceres hands to Ceres, in its parameters z (see the header comment):
/// exposed so that a test can check the gradient Ceres uses against finite differences.
/// Holds a reference to the problem.
class CeresObjective {
 public:
  /// rotation_offset −1 (none) or 0..n−3. Throws std::invalid_argument otherwise.
  CeresObjective(const Problem& problem, int rotation_offset);
  int ambient_size() const { return n_ + (offset_ >= 0 ? 1 : 0); }
  int tangent_size() const { return n_; }
  int rotation_offset() const { return offset_; }
  const Problem& problem() const { return problem_; }
  /// z for x (x clamped into the bounds first; strictly inside, see BoundMap).
  Eigen::VectorXd to_parameters(const Eigen::VectorXd& x) const;
  /// x for z (the quaternion normalised first).
  Eigen::VectorXd to_x(const Eigen::VectorXd& z) const;
  /// f(x(z)) and its gradient with respect to z (ambient coordinates). With `counter`
  /// the call is charged there (and refused once it is exhausted). False where f or the
  /// gradient is not finite, or the call was refused.
  bool evaluate(const Eigen::VectorXd& z, double& f, Eigen::VectorXd& gradient, EvaluationCounter* counter = nullptr) const;
  /// z ⊞ δ (Ceres' Plus of the manifold; plain addition without a rotation).
  Eigen::VectorXd plus(const Eigen::VectorXd& z, const Eigen::VectorXd& delta) const;
  /// Jᵀ ∂f/∂z, J = ∂(z ⊞ δ)/∂δ at δ = 0 (Ceres' PlusJacobian): the tangent-space gradient
  /// Ceres' line search follows.
  Eigen::VectorXd tangent_gradient(const Eigen::VectorXd& z, const Eigen::VectorXd& ambient_gradient) const;

 private:
  const Problem& problem_;
  int n_;
  int offset_;
  Bounds bounds_;
};

Result minimize_ceres(const Problem& problem, const Eigen::VectorXd& x0, const CeresOptions& options);

}  // namespace basin::opt

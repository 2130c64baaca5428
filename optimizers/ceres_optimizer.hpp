// basin/optimizers/ceres_optimizer.hpp — Ceres' line-search LBFGS behind Problem/Result.
//
// Ceres' GradientProblemSolver does not handle bounds (FACTS.md), so bounded variables are
// reparametrised: for l < u, x = m + r sin(y) with m = (l + u)/2, r = (u − l)/2, so every
// y maps into [l, u] and the chain rule gives ∂f/∂y = r cos(y) ∂f/∂x; for one finite bound,
// x = l + (√(1 + y²) − 1) (or u − …); free variables pass through. The problem must supply
// its gradient (value_and_gradient); basin's grasp likelihood does so by automatic
// differentiation (ceres::Jet) of its templated terms.
//
// The budget counts value and value+gradient calls alike; a call past it is refused (the
// solver sees a failed evaluation) and an iteration callback stops the solve, so the
// budget is never exceeded. Termination: CONVERGENCE → kConverged; NO_CONVERGENCE →
// kMaxIterations, or kBudgetExhausted when the budget was spent; USER_SUCCESS (the budget
// callback) → kBudgetExhausted; FAILURE → kFailure or kNoProgress. The solve is
// deterministic: the seed is recorded, not used.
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
  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

Result minimize_ceres(const Problem& problem, const Eigen::VectorXd& x0, const CeresOptions& options);

}  // namespace basin::opt

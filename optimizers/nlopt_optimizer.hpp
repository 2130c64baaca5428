// basin/optimizers/nlopt_optimizer.hpp — NLopt's methods behind basin's Problem/Result.
//
// Global methods (CRS2_LM, ISRES, ESCH, DIRECT_L, MLSL_LDS) need finite bounds on every
// variable (checked: std::invalid_argument otherwise). MLSL runs a local method from its
// low-discrepancy starts; its local tolerances default looser than NLopt's (FACTS.md).
// The evaluation budget is NLopt's maxeval, and the EvaluationCounter refuses any call past
// it, so the budget is never exceeded. NLopt's return codes map onto Termination:
//   SUCCESS, STOPVAL/FTOL/XTOL_REACHED → kConverged; MAXEVAL_REACHED → kBudgetExhausted;
//   MAXTIME_REACHED → kTimeLimit; ROUNDOFF_LIMITED → kNoProgress; FORCED_STOP → kBudgetExhausted
//   when the budget was spent, else kFailure; FAILURE, INVALID_ARGS, OUT_OF_MEMORY → kFailure.
//
// Seeding: NLopt's stochastic methods draw from NLopt's generator, seeded here with
// nlopt::srand(options.seed) before each run. Debian's libnlopt keeps that generator
// thread-local, so runs in different threads are reproducible each (tested: the grasp types
// optimised in parallel give the same plans as one after the other).
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "basin/optimizers/problem.hpp"
#include "basin/optimizers/result.hpp"

namespace basin::opt {

enum class NloptAlgorithm {
  kCrs2Lm,      ///< GN_CRS2_LM, controlled random search with local mutation
  kIsres,       ///< GN_ISRES, improved stochastic ranking evolution strategy
  kEsch,        ///< GN_ESCH, evolutionary algorithm
  kDirectL,     ///< GN_DIRECT_L, locally biased DIRECT
  kMlslLds,     ///< G_MLSL_LDS, multi-level single linkage (low-discrepancy) + local method
  kBobyqa,      ///< LN_BOBYQA (local, derivative-free)
  kNelderMead,  ///< LN_NELDERMEAD (local, derivative-free)
  kSbplx,       ///< LN_SBPLX (local, derivative-free)
  kLbfgs,       ///< LD_LBFGS (local, needs the gradient)
};

/// "crs2", "isres", "esch", "direct", "mlsl", "bobyqa", "neldermead", "sbplx", "lbfgs".
NloptAlgorithm nlopt_algorithm_from_name(const std::string& name);
std::string nlopt_algorithm_name(NloptAlgorithm a);

struct NloptOptions {
  NloptAlgorithm algorithm = NloptAlgorithm::kCrs2Lm;
  NloptAlgorithm local_algorithm = NloptAlgorithm::kBobyqa;  ///< MLSL's local method
  std::uint64_t seed = 1;
  std::int64_t max_evaluations = 10000;  ///< > 0 required: global methods do not stop otherwise
  double max_time_s = 0.0;               ///< 0 = no limit
  double ftol_rel = 0.0;                 ///< 0 = off
  double xtol_rel = 0.0;                 ///< 0 = off
  double local_ftol_rel = 1e-4;          ///< MLSL's local method
  double local_xtol_rel = 1e-3;
  int population = 0;                    ///< 0 = NLopt's default (CRS2 10(n+1), ISRES 20(n+1))
  /// Throws std::invalid_argument naming the bad value.
  void validate() const;
};

Result minimize_nlopt(const Problem& problem, const Eigen::VectorXd& x0, const NloptOptions& options);

}  // namespace basin::opt

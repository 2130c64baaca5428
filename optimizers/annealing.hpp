// basin/optimizers/annealing.hpp — the paper's simulated annealing (Sec. VI.D–E).
//
// A population of candidates is annealed in lock step: at time step k = 1..K the
// temperature is T_k = T_1 + (T_K − T_1)(k − 1)/(K − 1) (linear, Sec. VI.D), and every
// candidate takes one Metropolis step: a proposal x' = clamp(x + T_k · s ⊙ z), z ~ N(0, I),
// with s the per-variable step scale at T = 1, is accepted if f(x') ≤ f(x) or with
// probability exp(−(f(x') − f(x)) / T_k). At the selection steps (the paper: 1 and 50) the
// population is ranked by the selection cost (the objective, or a caller's criterion such
// as the objective plus the collision expert, Eq. 22) and only the best fraction (10 %) is
// kept (Sec. VI.E).
//
// For the grasp problem the flat vector is (wrist translation, wrist rotation vector,
// joints); the paper's steps — translation ~3 mm × T, rotation with vMF κ ≈ 500/T², joints
// Gaussian × T — become s = (3 mm ×3, 1/√500 rad ×3, σ_joint ×D): a vMF of concentration
// κ on small angles has per-axis standard deviation ≈ 1/√κ, here T/√500.
//
// Each candidate draws from its own stream Rng(seed).split(original index), so the result
// does not depend on the population's order, and the same seed gives the same trace.
// Execution order: with one problem per candidate and no evaluation budget, the chains do
// not interact between two selection steps, so each candidate runs all the steps of a stage
// in a row (its problem's data stay in the cache: 1.3× faster on the grasp likelihood,
// docs/performance.md) and the trace is replayed in lock-step order afterwards; otherwise
// the population steps in lock step. Both orders give the same result, bit for bit.
// Selection-cost evaluations are part of the shared population strategy and are not
// charged to the optimiser's evaluation budget.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "basin/optimizers/problem.hpp"
#include "basin/optimizers/result.hpp"

namespace basin::opt {

/// Whether a point may be moved to: (the candidate's origin index, the proposal) → allowed.
using Feasible = std::function<bool(std::size_t origin, const Eigen::VectorXd& x)>;

struct AnnealingOptions {
  std::uint64_t seed = 1;
  int steps = 500;                       ///< K
  double temperature_start = 1.0;        ///< T_1
  double temperature_end = 0.1;          ///< T_K
  Eigen::VectorXd step_scale;            ///< s: proposal std per variable at T = 1 (required)
  std::vector<int> selection_steps = {1, 50};
  double selection_keep = 0.1;           ///< fraction kept at each selection step
  std::int64_t max_evaluations = 0;      ///< over the whole population; ≤ 0 = unlimited
  /// Threads for the candidates' steps and selection costs (the caller's included; ≤ 1:
  /// serial). Used only when every candidate has its own problem and there is no budget
  /// (max_evaluations ≤ 0); the problems and the selection cost must then be safe to call
  /// concurrently on DIFFERENT problems. The result is the same, bit for bit, at any count:
  /// each candidate's step depends only on its own stream, and the best point is taken in
  /// index order afterwards.
  int threads = 1;
  /// Optional constraint on the Metropolis steps: a proposal it refuses is rejected without
  /// evaluating the objective (no evaluation counted; the candidate's stream advances as if
  /// it had been evaluated, so the other candidates' steps do not change). The starting
  /// points are not checked: a candidate that starts outside may stay there until a
  /// proposal inside is accepted. Called concurrently on different candidates when
  /// `threads` > 1.
  Feasible feasible;
  /// Optional: the order in which the candidates' work is scheduled until the first
  /// selection (a permutation of the starts' indices; empty: index order), e.g. candidates
  /// that read the same data next to each other. A hint: the result does not depend on it.
  std::vector<std::size_t> schedule_order;

  /// Throws std::invalid_argument naming the bad value.
  void validate(int dimension) const;
};

struct Candidate {
  Eigen::VectorXd x;
  double cost = kInfinity;
  std::size_t origin = 0;  ///< index of the starting point it came from
};

struct PopulationResult {
  Result summary;                   ///< the best point evaluated; trace: one row per step
  std::size_t best_origin = 0;      ///< the start (and problem) the best point belongs to
  std::vector<Candidate> population;  ///< survivors, sorted by cost (best first)
};

/// Ranks a candidate at a selection step: (its origin index, x, its current cost) → score.
using SelectionCost = std::function<double(std::size_t origin, const Eigen::VectorXd& x, double cost)>;

/// Anneals the population `starts`, all on one problem. `selection_cost` (optional) ranks
/// candidates at the selection steps; by default the candidate's cost.
PopulationResult anneal(const Problem& problem, const std::vector<Eigen::VectorXd>& starts,
                        const AnnealingOptions& options, const SelectionCost& selection_cost = {});

/// Same, each candidate on its own problem: starts[i] is annealed on *problems[i] (all of
/// the same dimension; e.g. one grasp-likelihood problem per candidate, each with its own
/// reference wrist pose). The budget counts the evaluations of all problems together;
/// summary.x is the best point evaluated, on problems[best_origin].
PopulationResult anneal(const std::vector<const Problem*>& problems, const std::vector<Eigen::VectorXd>& starts,
                        const AnnealingOptions& options, const SelectionCost& selection_cost = {});

}  // namespace basin::opt

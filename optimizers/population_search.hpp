// basin/optimizers/population_search.hpp — one population-level strategy, any optimiser.
//
// The paper's search (annealing.hpp) is a population strategy as much as an optimiser: N
// starts, evaluations in stages, and at the selection steps only the best fraction by a
// selection cost survives. To compare optimisers and not strategies, every method here runs
// inside the SAME strategy: the same starts (one problem per start), the same selection
// cost, the same selection points, the same keep fraction and the same total budget; only
// what happens to a candidate between two selections differs.
//
// Stages. With selection steps s_1 < … < s_m (sorted, repeats dropped) of K annealing steps
// and keep fraction ρ, the population is P_0 = N, P_j = max(1, ⌈ρ P_{j−1}⌉) after selection
// j, and annealing spends (stage_plan)
//   stage 0:  E_0 = N + N·s_1            (the starts, then steps 1..s_1)
//   stage j:  E_j = P_j·(s_{j+1} − s_j)  (0 < j < m)
//   stage m:  E_m = P_m·(K − s_m)        (with m = 0: E_0 = N + N·K)
// in all B_SA = Σ E_j evaluations (N = 10 000, K = 500, s = {1, 50}, ρ = 0.1: 20 000 +
// 49 000 + 45 000 = 114 000). The budget B (PopulationSearchOptions::budget; 0 means B_SA)
// is split over the stages in the same proportions, E'_j = ⌊E_j B / B_SA⌋, and within a
// stage evenly over its candidates, b = ⌊E'_j / P_j⌋ each, the first E'_j mod P_j
// candidates (the better ranked) one more. At the defaults: 2 evaluations per start in
// stage 0, 49 per candidate in stage 1, 450 in stage 2 — the annealing's own spend per
// chain. A selection step ranks by the selection cost (stable sort, ties by rank) exactly as
// annealing does. The budget is never exceeded: every call any method makes goes through the
// candidate's EvaluationCounter (inside minimize_nlopt / minimize_ceres) with its b as the
// limit, and the sum of the b's is at most B (checked after the search).
//
// Methods (search_method_from_name):
//   sa        the paper's annealing, opt::anneal, unchanged (budget 0: unlimited, i.e. its
//             own B_SA; a budget > 0 is its max_evaluations and truncates it when smaller).
//   crs2, isres, esch, direct, mlsl
//             NLopt's global methods (nlopt_optimizer.hpp), run per candidate per stage from
//             the candidate's point with its b evaluations (the first is the start, charged),
//             over the box [x − h, x + h] ∩ the problem's bounds around the candidate's
//             current point x, h = box_half_width (+∞ entries: the problem's bounds). mlsl is
//             MLSL_LDS with `mlsl_local` (BOBYQA) as its local method. A candidate with b < 2
//             is only evaluated (once, if it has not been). Population of crs2/isres/esch:
//             nlopt_population, or when 0 max(n + 1, b/4) (NLopt's defaults 10(n+1),
//             20(n+1) would exceed b at every stage). Each run's seed:
//             Rng(annealing.seed).split(stage).split(origin).
//   ceres     Ceres LBFGS (ceres_optimizer.hpp, with rotation_offset: the quaternion
//             manifold) per candidate per stage from its point, at most b evaluations,
//             ceres_max_iterations iterations; it may stop early (converged) and leave budget
//             unspent.
//   sa+ceres  the annealing with its schedule compressed so that it spends at most
//             (1 − refine_fraction)·B: the same selection steps, the last stage shortened to
//             K' = s_m + ⌊((1 − f)B − Σ_{j<m} E_j)/P_m⌋ steps (≥ s_m, ≤ K; the temperature
//             runs T_1 → T_K over K' steps), then Ceres from each survivor with an even share
//             of what is left of B. At the defaults K' = 272: 91 200 + 22 800 evaluations.
//             A budget too small for the stages before the last truncates the annealing at
//             (1 − f)·B (it may then end before its last selection).
//   multistart-ceres
//             select, then refine: the N starts are evaluated once (N evaluations), the
//             selection steps are applied to them back to back (N → P_1 → … → P_m by the
//             selection cost), and Ceres runs from each of the P_m selected starts with an
//             even share of B − N. The one method whose selections do not sit at the
//             annealing's budget points: it asks whether refining before selecting matters.
// A candidate's point after a run is the best the run evaluated (never worse than where it
// started, since the start is evaluated first); its cost is the problem's value there.
//
// Result: PopulationResult as for annealing. summary.trace: for sa the annealing's rows (one
// per step); otherwise one row each time the population's best improves (iteration = row
// number, current = the improving value, control = stage index) and one at the end of every
// stage (current = the median cost of the population). evaluations and
// gradient_evaluations are the totals over every problem (one value+gradient call = one
// evaluation). termination: kBudgetExhausted when the whole budget was spent, else
// kConverged (the local runs stopped early) — or annealing's own for sa.
//
// Determinism: one candidate's runs depend only on its origin, stage and the seed; the
// population is processed in order in the calling thread, so the same inputs give the same
// result. NLopt's generator is thread-local in Debian's libnlopt (a 2.5 kB TLS block, the
// Mersenne Twister state) and is reseeded before every run, so searches on different
// threads do not disturb each other.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/optimizers/annealing.hpp"
#include "basin/optimizers/nlopt_optimizer.hpp"
#include "basin/optimizers/problem.hpp"
#include "basin/optimizers/result.hpp"

namespace basin::opt {

enum class SearchMethod { kAnnealing, kCrs2, kIsres, kEsch, kDirect, kMlsl, kCeres, kAnnealingCeres, kMultistartCeres };

/// "sa", "crs2", "isres", "esch", "direct", "mlsl", "ceres", "sa+ceres", "multistart-ceres".
SearchMethod search_method_from_name(const std::string& name);
std::string search_method_name(SearchMethod method);
/// Every name, in the enum's order.
std::vector<std::string> search_method_names();

/// The annealing's stages (see the header comment).
struct StagePlan {
  std::vector<int> selection_steps;      ///< sorted, unique
  std::vector<std::size_t> population;   ///< P_j, stage j = 0..m
  std::vector<std::int64_t> annealing;   ///< E_j
  std::int64_t annealing_total = 0;      ///< B_SA
};
/// Throws std::invalid_argument for no starts, steps < 1, a selection step outside 1..steps
/// or keep outside (0, 1].
StagePlan stage_plan(std::size_t starts, int steps, const std::vector<int>& selection_steps, double keep);

struct PopulationSearchOptions {
  SearchMethod method = SearchMethod::kAnnealing;
  /// The strategy (seed, steps K, selection steps, keep fraction) and, for sa and sa+ceres,
  /// the annealing itself. Its max_evaluations is ignored: `budget` rules.
  AnnealingOptions annealing;
  std::int64_t budget = 0;               ///< total over the population; 0: B_SA
  Eigen::VectorXd box_half_width;        ///< NLopt methods: required, > 0 (may be +∞)
  int nlopt_population = 0;              ///< crs2/isres/esch; 0: max(n + 1, b/4)
  NloptAlgorithm mlsl_local = NloptAlgorithm::kBobyqa;
  int rotation_offset = -1;              ///< Ceres: the quaternion block (−1: none)
  int ceres_max_iterations = 1000;
  double refine_fraction = 0.2;          ///< sa+ceres: share of the budget left to Ceres
  /// Throws std::invalid_argument naming the bad value.
  void validate(int dimension) const;
};

/// The search (see the header comment). problems[i] belongs to starts[i]; all of one
/// dimension; `selection_cost` as for anneal (default: the cost).
PopulationResult search_population(const std::vector<const Problem*>& problems, const std::vector<Eigen::VectorXd>& starts,
                                   const PopulationSearchOptions& options, const SelectionCost& selection_cost = {});

}  // namespace basin::opt

// basin/infer/pipeline.hpp — grasp inference for a novel object, end to end (paper Sec. VI).
//
//   infer(models, cloud, hand, options, rng):
//   1. the object model O of the cloud (cloud/object_model.hpp; the features' neighbourhood
//      radius and voxel are the models' own, LearnOptions, unless features_from_models is
//      false);
//   2. the query densities Q^g_{b,i} of every contact model of every example (Alg. 1,
//      query_density.hpp);
//   3. per grasp type g, `seeds` initial candidates (Sec. VI.B): an example b at random
//      (among those with at least one contact model), a link i at random among its contact
//      models, s ~ Q_i, h_c ~ C^g clamped to the joint limits, and the wrist that puts link i
//      at s with configuration h_c (hand::wrist_pose_from_link, the seed link's inverse
//      kinematics). Then the reach-to-grasp trajectory (Sec. VI.C): among all trajectories of
//      all examples of the type, trajectory j with probability
//          ∝ exp(−|h_c^e(j) − h_c|² / (2σ²)),  h_c^e(j) its final configuration,
//      σ = trajectory_sigma (default: the type's configuration-model σ, 0.1 rad). The choice
//      is fixed for the candidate; its warp is recomputed in every evaluation
//      (likelihood.hpp);
//   4. the paper's simulated annealing (opt::anneal, one Problem per candidate; with
//      select_across_types, the default, one population of every type's candidates, as the
//      paper ranks them, or one population per grasp type): `steps` = 500 steps, T linear 1 → 0.1, proposal scales
//      at T = 1: translation 3 mm, rotation 1/√500 rad (vMF κ ≈ 500/T² ⇒ σ ≈ T/√500),
//      joints 0.05 rad (about a third of the configuration model's σ: a step moves a joint
//      less than the spread of the examples); the objective is Eq. 21 (LikelihoodOptions::
//      objective); at steps 1 and 50 only the best 10 % by Eq. 24 with the collision expert
//      W survive (Sec. VI.E). With 10 000 seeds: 10 000 candidates at step 1, 1 000 for steps
//      2–50, 100 for steps 51–500 per type (≈ 115 000 evaluations per type); across types the
//      same totals (30 000, 3 000, 300 for three types), but each type keeps what its
//      candidates' ranks among all give it (the paper: "rank all the generated grasps across
//      all the grasp types during selection steps"). Deviation:
//      with ReachabilityOptions::at_selection (default) an unreachable candidate (step 5's
//      test) ranks last at the selection steps. The paper prunes only after annealing; but
//      the table is not in the object's cloud, so nothing else keeps the hand out of it, and
//      pruning only at the end dropped 296 of 300 survivors on the catalogue mug (models
//      learned from a 3-trajectory demonstration set, seed 1);
//      Other optimisers (InferOptions::optimizer, optimizers/population_search.hpp): the
//      same population strategy — the same seeds (the same streams), the same selection
//      steps with the same Eq. 24 + W + reachability selection cost and keep fraction, at
//      the same budget points, the same budget per grasp type (InferOptions::budget; 0: what
//      the annealing spends, ≈ 114 000 at the defaults) — and only the moves between two
//      selections differ. Stage budgets are the annealing's own, E_0 = 2N (the seeds, then
//      step 1), E_1 = 49·N/10, E_2 = 450·N/100 (scaled by budget/B_SA when a budget is
//      given), spread evenly over the candidates of the stage: 2, 49 and 450 evaluations per
//      candidate at the defaults. Each candidate runs on its own problem (its seed's
//      reference wrist, trajectory and example):
//        crs2, isres, esch, direct, mlsl (MLSL_LDS + BOBYQA): NLopt over the box around the
//          candidate's current x: wrist translation ± SearchOptions::box_translation (2 cm),
//          rotation vector ± box_rotation (0.2 rad), joints ± box_joint (0.3 rad), each
//          intersected with the problem's bounds (±5 cm, ±0.5 rad about the seed's wrist, the
//          joint limits; box_joint = ∞ gives the joint limits). The start is the first
//          evaluation of every run (charged);
//        ceres: LBFGS (ceres::GradientProblem) with the wrist rotation on the quaternion
//          manifold (ceres_optimizer.hpp, rotation_offset 3), translation and joints bounded
//          by reparametrisation, gradients by the likelihood's chain rule (GraspLikelihood::cost_and_gradient); runs stop when
//          converged, leaving budget unspent;
//        sa+ceres: the annealing on a schedule compressed to (1 − refine_fraction) of the
//          budget (the last stage shortened; 272 steps at the defaults), then Ceres from each
//          of the survivors with an even share of the rest (228 evaluations each);
//        multistart-ceres: every seed evaluated once, both selections applied to the seeds,
//          then Ceres from the 1 % kept with an even share of the rest.
//      One value+gradient call counts as one evaluation (wall times show the difference).
//      The TypeReport's `annealing` holds that optimiser's Result (trace: one row per
//      improvement of the type's best and per stage end; see population_search.hpp);
//   5. all survivors of all types are ranked together by Eq. 24 (normalised, with W);
//      unreachable grasps are pruned (ReachabilityOptions): at any waypoint of the warped
//      trajectory the hand's lowest point is below the table plane z = table_z by more than
//      table_margin (the cloud's frame is the world frame, table top at z = 0, as
//      `basin sense` writes it), or the wrist is farther than workspace_radius from the
//      centre of the cloud's bounding box; or the plan STARTS in collision: at the first
//      waypoint the open hand (σ = 0, as every demonstration starts and as the default motor
//      profile executes it) holds a point of the cloud (W's cloud) deeper than
//      start_penetration (1 mm). Deviation: the paper's W only penalises that softly (the
//      first waypoint weighs 1/N, and a box's depth saturates at its half-width: ≈ 0.04 nats
//      for 6 mm), but a trial cannot start there — the simulator has the object inside the
//      hand at t = 0 ("deep interpenetration") or pushes it away, and a robot could not get
//      there. Measured (docs/decisions.md): on the validation objects all 12 of 162 plans whose start
//      held a cloud point (3–19 mm) failed, and every other start held none;
//   6. the best `top` grasps, best first.
//
// Cost at the default workload: ≈ 345 000 likelihood evaluations (≈ 20–35 µs each on one
// core; most of it the query densities' truncated kernel sums) and one query density per
// contact model (69 for the shipped models). Measured on the catalogue mug with the models
// learned from data/demos: 5.6–6.1 s wall on 2 cores idle (benchmarks/bench_infer.cpp,
// BM_InferFull*; the stages in docs/performance.md). Smaller workloads: seeds, query.kernels,
// steps.
//
// Randomness: infer draws nothing from `rng` itself; it uses the streams rng.split(k) (pure
// functions of rng's seed): query densities from split(0), seeds of type t from
// split(1).split(t), annealing of type t from split(2).split(t). Types run in parallel on
// `threads` threads (default: one per type); the result depends on neither the thread count
// nor the order.
// Same seed → the same grasps, bit for bit.
//
// Errors (std::invalid_argument, naming the value): bad options; models for another hand
// (joint names or link names differ); a cloud with fewer than min_cloud_points points or
// that yields no surface feature; models with no example carrying a contact model.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/cloud/mesh.hpp"
#include "basin/cloud/object_model.hpp"
#include "basin/core/pose.hpp"
#include "basin/core/rng.hpp"
#include "basin/formats/grasp_plan.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/infer/likelihood.hpp"
#include "basin/infer/query_density.hpp"
#include "basin/learn/grasp_model.hpp"
#include "basin/optimizers/result.hpp"

namespace basin::infer {

struct ReachabilityOptions {
  bool enabled = true;
  /// Also at the selection steps: an unreachable candidate's selection cost is +∞, so the
  /// survivors are reachable ones (see step 4).
  bool at_selection = true;
  /// Also at every annealing step (a deviation from the paper, off by default): a
  /// proposal whose plan would be unreachable is refused (opt::AnnealingOptions::feasible), so
  /// a candidate reachable at a selection step stays reachable to the end. Without it the
  /// annealing after step 50 can walk survivors below the table, which the cloud does not
  /// show (on a plate across types all 300 ended unreachable: no grasp). Annealing only.
  bool during_search = false;
  double table_z = 0.0;           ///< m, the table plane (world z)
  double table_margin = 0.005;    ///< m the hand may reach below the table plane
  double workspace_radius = 0.6;  ///< m, wrist distance from the cloud's bounding-box centre
  /// m: the deepest the cloud may reach into the open hand (σ = 0) at the trajectory's FIRST
  /// waypoint, where a trial starts it (see step 5); ∞: not checked. ≥ 0.
  double start_penetration = 0.001;
  void validate() const;
};

/// How a non-annealing optimiser searches around each candidate (see step 4).
struct SearchOptions {
  double box_translation = 0.02;  ///< m, ± per axis about the candidate (NLopt's global methods)
  double box_rotation = 0.2;      ///< rad, ± per rotation-vector coordinate
  double box_joint = 0.3;         ///< rad, ± per joint; ∞: the joint limits
  int nlopt_population = 0;       ///< crs2/isres/esch; 0: max(n + 1, b/4) for a run of b evaluations
  int ceres_max_iterations = 1000;
  double refine_fraction = 0.2;   ///< sa+ceres: the budget share of the Ceres refinement
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct InferOptions {
  QueryOptions query;                   ///< K_Q = 10 000, 5 σ truncation, 256-kernel fallback
  LikelihoodOptions likelihood;         ///< bounds, collision expert, objective (Eq. 21)
  cloud::ObjectModelOptions object;     ///< the object model O
  bool features_from_models = true;     ///< O's feature radius and voxel = the models'
  int seeds = 10000;                    ///< initial candidates per grasp type
  double trajectory_sigma = 0.0;        ///< rad; 0 → the type's configuration σ
  int steps = 500;                      ///< annealing steps K
  double temperature_start = 1.0;       ///< T_1
  double temperature_end = 0.1;         ///< T_K
  double step_translation = 0.003;      ///< m at T = 1
  double step_rotation = 0.044721359549995794;  ///< rad at T = 1 (1/√500)
  double step_joint = 0.05;             ///< rad at T = 1
  std::vector<int> selection_steps = {1, 50};
  double selection_keep = 0.1;
  ReachabilityOptions reachability;
  int top = 10;                         ///< grasps returned
  /// The soft collision expert W of Eq. 22 at the selection steps; false (an ablation) makes
  /// W = 1 everywhere.
  bool use_collision_expert = true;
  /// The points W scores penetration against; null (the paper): the sensed cloud itself.
  /// Another cloud (several views, a completed or known shape, in the same world frame) lets
  /// W see the parts one view misses; query densities and reachability still use the sensed
  /// cloud. Must outlive infer(); at least one finite point.
  const cloud::PointCloud* collision_cloud = nullptr;
  int threads = 0;                      ///< grasp types annealed in parallel; 0: one thread per type
  /// The selection steps rank the candidates of EVERY type together (the paper, Sec. VI.E:
  /// "rank all the generated grasps across all the grasp types during selection steps"): one
  /// population of all types' seeds, so a type that scores badly early keeps fewer than 10 %
  /// of its seeds, or none. The default, a fidelity decision taken before
  /// the test set was run with it and kept: on the validation objects neither better nor
  /// worse, on the test set's five placements 43 of 75 lifted against 54 per type
  /// (docs/decisions.md). false (`basin bench`'s default, whose tables were made so): one population per type, each
  /// keeping its own best 10 %. When true the candidates' steps and selection costs
  /// run on `threads` threads (0: the hardware's), the streams are rng.split(3) (with one
  /// type its own, rng.split(2).split(t): then the two selections give the same result), `budget` is
  /// still per type (the one search gets budget × types), and the one search's Result
  /// (evaluations, trace) is reported on the first type's TypeReport.
  bool select_across_types = true;
  std::size_t min_cloud_points = 100;
  std::vector<std::string> types;       ///< grasp types to search; empty = all
  /// The optimiser inside the population strategy (step 4): "sa" (the paper's annealing,
  /// the default), "crs2", "isres", "esch", "direct", "mlsl", "ceres", "sa+ceres",
  /// "multistart-ceres" (opt::search_method_names()).
  std::string optimizer = "sa";
  /// Likelihood evaluations per grasp type; 0: what the annealing spends at this workload.
  /// With "sa" a smaller budget truncates the annealing.
  std::int64_t budget = 0;
  SearchOptions search;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// One reach-to-grasp trajectory of a type: example and index in its bundle.
struct TrajectoryRef {
  int example = -1;
  int trajectory = -1;
};
/// Every trajectory of every example of the type, examples in order.
std::vector<TrajectoryRef> type_trajectories(const learn::TypeModel& type);
/// The multinomial of Sec. VI.C over type_trajectories(type): p_j ∝ exp(−|h_c^e(j) − h_c|²/2σ²),
/// normalised in the log domain. Throws std::invalid_argument for a bad σ, sizes or no trajectory.
std::vector<double> trajectory_probabilities(const learn::TypeModel& type, const Eigen::VectorXd& configuration,
                                             double sigma);

/// An initial candidate (Sec. VI.B–C).
struct Seed {
  int example = -1;        ///< index into TypeModel::examples
  int contact = -1;        ///< the seed link's contact model (index into the example's)
  TrajectoryRef trajectory;
  Pose world_T_link;       ///< s ~ Q_i
  Pose world_T_wrist;      ///< the wrist putting the seed link at s
  Eigen::VectorXd configuration;  ///< h_c ~ C^g, clamped
};

/// `count` seeds of one type; seed n draws from rng.split(n). queries[b] are the query
/// densities of example b (query_density.hpp's order). Examples without query densities
/// are never chosen; throws std::invalid_argument if no example has one.
std::vector<Seed> make_seeds(const hand::HandModel& hand, const learn::TypeModel& type,
                             const std::vector<std::vector<QueryDensity>>& queries,
                             const density::VectorDensity& configuration_model, int count, double trajectory_sigma,
                             const Rng& rng);

/// Whether a warped trajectory is reachable (see step 5); `reason` names the failure.
/// `cloud` (may be null: not checked) is what the start pose must be clear of.
bool reachable(const hand::HandModel& hand, const WarpedTrajectory& trajectory, const ReachabilityOptions& options,
               const Eigen::Vector3d& workspace_centre, std::string* reason = nullptr,
               const hand::PointGrid* cloud = nullptr);

struct RankedGrasp {
  std::string type;
  int type_index = -1;       ///< into GraspModels::types
  int example = -1;          ///< into TypeModel::examples
  int example_id = -1;       ///< ExampleModel::index
  int seed = -1;             ///< the initial candidate it came from
  int seed_link = -1;        ///< the seed link (hand link index)
  TrajectoryRef trajectory;
  Eigen::VectorXd x;         ///< the optimiser's variables (likelihood.hpp)
  Pose world_T_reference;
  Pose world_T_wrist;        ///< equilibrium wrist pose
  Eigen::VectorXd configuration;  ///< equilibrium configuration h_c
  LikelihoodTerms terms;
  std::vector<std::string> query_links;  ///< link names of terms.per_link
  double cost = 0.0;         ///< −log ‖L‖ (Eq. 24, with W)
  double likelihood() const { return -cost; }
  WarpedTrajectory warped;   ///< the reach-to-grasp trajectory to execute
};

struct TypeReport {
  std::string type;
  int examples = 0;          ///< examples with query densities
  int query_densities = 0;
  int seeds = 0;
  int survivors = 0;
  int unreachable = 0;       ///< survivors pruned
  opt::Result annealing;     ///< termination, evaluations, trace (one row per step)
  double wall_s = 0.0;
};

struct InferResult {
  std::vector<RankedGrasp> grasps;  ///< best first, at most options.top
  std::vector<TypeReport> types;
  int n_q_max = 0;                  ///< N_Q^max of Eq. 24
  std::size_t cloud_points = 0;
  std::size_t object_features = 0;
  int ranked = 0;                   ///< survivors of all types
  int unreachable = 0;              ///< of them pruned
  double object_s = 0.0, query_s = 0.0, anneal_s = 0.0, total_s = 0.0;  ///< wall times
};

/// Progress messages (one line each, no newline).
using Progress = std::function<void(const std::string&)>;

/// Throws std::invalid_argument unless the models were learned for this hand (the same
/// coordinates in the same order, contact links that exist with the same names).
void check_models_match_hand(const learn::GraspModels& models, const hand::HandModel& hand);

/// The pipeline (see the header comment).
InferResult infer(const learn::GraspModels& models, const cloud::PointCloud& cloud, const hand::HandModel& hand,
                  const InferOptions& options, Rng& rng, const Progress& progress = {});

/// The result as a grasp plan (formats/grasp_plan.hpp), best first: per grasp the warped wrist
/// trajectory and motor (σ clamped to [0, 1]), type, score = likelihood (−cost, Eq. 24),
/// configuration, joint_names, and extra fields: "example", "trajectory"
/// ({"example", "index"}), "likelihood", "terms" ({"config", "query", "collision",
/// "query_weight", "normalised_query", "per_link": {link: −log Q_i}, "penetration_m": [...]}),
/// "wrist_pose" ([x, y, z, qw, qx, qy, qz]), "seed". `object` names the object if known.
formats::GraspPlan to_grasp_plan(const InferResult& result, const hand::HandModel& hand, const std::string& object = "",
                             formats::MotorProfile motor = formats::MotorProfile::kCloseAfterArrival);

/// The annealing traces: header `type,step,temperature,evaluations,best,median`, one row
/// per type per step (step 0: the initial population); best and median are −log L of the
/// annealing objective. No wall times, so the same seed gives the same file.
void write_trace_csv(std::ostream& out, const InferResult& result);

}  // namespace basin::infer

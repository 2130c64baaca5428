// basin/eval/evaluation.hpp — the grasp-transfer experiment: sense → infer → execute.
//
// One trial of an object at one placement (paper Sec. VII):
//   1. the object rests on the table at its rest pose; a camera takes ONE view of it
//      (cloud::sense, default table-top view aimed by objects::camera_looking_at);
//   2. inference on that cloud with the learned models (infer::infer): the best reachable
//      grasp over every grasp type (Eq. 24 ranking);
//   3. that grasp's wrist trajectory and motor signal are executed in simulation
//      (sim::run_trial: approach, close, settle, lift 0.2 m, hold 2 s, six disturbances) —
//      or, with the verification step (EvaluationOptions::verify_top > 0; basin's default in
//      the CLI, past the paper), the first of the best verify_top grasps that lifts a proxy
//      body guessed from the same cloud (objects/proxy.hpp) is (with ProxyCheck::errors > 0:
//      the one that lifts it most often, see choose_on_proxy). With the candidate audit
//      (EvaluationOptions::audit_top, a diagnostic) each of the best K is also tried on the
//      proxy and on the object itself, so that choice rules can be scored offline (audit_csv).
//
// Placements. Placement 0 is the object at its rest pose seen by the default view (the one
// whose coverage the catalogue checks). Placement k > 0 turns the object about the vertical
// by an azimuth drawn uniformly in [0°, 360°) and shifts it by up to ±2 cm in x and y, from
// the object's own stream Rng(seed).split(hash(name)).split(k); the same camera looks at it.
// So "N placements" means N poses, each seen once.
//
// The random-grasp baseline replaces step 2: a wrist pose facing the object within reach
// (the palm's normal, palm +x, pointing at the cloud's centre from a random direction of the
// upper half-space, 8–12 cm away, random roll about that normal), approached from 10 cm
// further out, the hand closing during the last half of the approach.
//
// Every random choice flows from options.seed; the same seed gives the same records.
//
// Scenes (pictures of the trials). When asked (a TrialDetail out-parameter, or an observer
// for evaluate), a trial also hands back what it saw and did: the placed object, the camera,
// the cloud, the executed plan with its predicted equilibrium (wrist pose, configuration) and
// the simulated result, including its first and last simulated states. make_scene turns that
// into a small picture-ready Scene (cloud subsampled evenly to <= 3 000 points, the posed hand
// collision meshes of the prediction and of the simulated equilibrium, the object mesh
// simplified by vertex clustering), scene_json writes it (format below). Asking for the
// detail changes no result: the record, and records_csv, are the same bit for bit.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "basin/cloud/mesh.hpp"
#include "basin/cloud/sensor.hpp"
#include "basin/core/pose.hpp"
#include "basin/core/rng.hpp"
#include "basin/hand/geometry.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/infer/pipeline.hpp"
#include "basin/learn/grasp_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/objects/proxy.hpp"
#include "basin/sim/trial.hpp"

namespace basin::eval {

enum class Planner { kInference, kRandom };

/// How hard the verification step tries each grasp on the proxy (choose_on_proxy): besides
/// the planned trial, `errors` trials with the whole wrist trajectory moved by exactly
/// error_m and turned by error_rad (sim::WristError): a grasp that lifts the proxy only when
/// executed exactly as planned is a coin (docs/history.md). Defaults: none; the size
/// when errors > 0 is 3 mm and 2 degrees. Measured on the dev set (2 errors:
/// +5/−4 of 72 paired trials against none) and not adopted (docs/decisions.md).
///
/// `margin` (an experiment; 0, off, by default): a trial's margin is how close its
/// hold came to the lift test's limits, max(displacement / max_displacement, rotation /
/// max_rotation_deg) (in [0, 1) for a lift; a trial that does not lift has none), and a grasp's
/// is the worst of its trials'. With margin m > 0 a grasp that lifts every time stops the
/// search only if its margin is below m, and between grasps of one score the smaller margin
/// wins (ties to the better rank): a plan whose proxy turned 12 degrees in the hand is kept
/// only if no neighbour holds it stiller (on the dev audits, a proxy that re-seated in the hand
/// foretold an object that re-seated past the limit: docs/decisions.md).
///
/// `light` (an experiment; 0, off, by default): one more trial per grasp, as
/// planned, on a copy of the proxy whose mass (and inertia) is `light` times the proxy's, in
/// (0, 1]: a view gives no weight, and the prior's one mass cannot stand for both a heavy body
/// (which a weak grasp drops) and a light one (which the closing fingers push away before they
/// hold it). A grasp then scores out of 2 + errors.
struct ProxyCheck {
  int errors = 0;
  double error_m = 0.003;
  double error_rad = 2.0 * 3.14159265358979323846 / 180.0;
  double margin = 0.0;
  double light = 0.0;
  /// Trials per grasp: 1 (as planned) + errors + (1 with light > 0).
  int trials() const { return 1 + errors + (light > 0 ? 1 : 0); }
  /// Throws std::invalid_argument naming the field and the value.
  void validate() const;
};

struct EvaluationOptions {
  infer::InferOptions infer;
  sim::TrialOptions trial;
  cloud::CameraParams camera;  ///< the default view (azimuth/elevation replaced for k > 0)
  int placements = 1;
  std::uint64_t seed = 1;
  Planner planner = Planner::kInference;
  /// How the inferred grasp's motor signal is executed (sim/grasp_plan.hpp).
  sim::MotorProfile motor_profile = sim::MotorProfile::kCloseAfterArrival;
  /// An experiment, 0 (off) by default: > 0 with kCloseAfterArrival makes W pose the open
  /// hand at the reach waypoints with this α (1/m; infer::matched_to_motor, applied to
  /// `infer` before inference).
  double reach_alpha = 0.0;
  /// Placements run concurrently by evaluate (each on its own thread, with inference's own
  /// threads inside it); ≥ 1. The records, the observer's calls and the per-trial progress
  /// line come out in the same order, and are the same, whatever the count (only the
  /// wall times infer_s and trial_s differ).
  int jobs = 1;
  /// A folder to keep each trial's plan in (`<dir>/<scene_file_name>`, see plan_record_json),
  /// so that the same plans can be executed again under other trial options; empty: none.
  /// The plan executed is then the one kept as read back from its JSON (quaternions
  /// renormalised: at most a last-bit change from the run without plans_out).
  std::string plans_out;
  /// A folder of such plans (an earlier run's plans_out) to execute instead of planning:
  /// sensing and the trial run as usual, inference does not (infer_s is 0). Each record
  /// must be for the same object, placement, seed and planner (else std::invalid_argument
  /// naming the file); a missing file is a FileError. The motor profile is applied to the
  /// recorded plan, so a replay may use another one. Empty: plan. Not with plans_out.
  std::string replay_plans;
  /// An error of execution (sim::WristError), off (0, 0) by default: each trial's plan is
  /// executed with its whole wrist trajectory moved by exactly wrist_error_m (m) and turned by
  /// wrist_error_rad (rad) about its final position, in directions drawn from a stream of
  /// (seed, object, placement, wrist_error_seed) that no other draw uses — so sensing and
  /// inference are unchanged, and a replay with another wrist_error_seed is another draw of
  /// the same size. The plan kept by plans_out is the one planned, without the error. What
  /// for: how sensitive a verdict is to the plan (docs/history.md).
  double wrist_error_m = 0.0;
  double wrist_error_rad = 0.0;
  std::uint64_t wrist_error_seed = 1;
  /// The verification step (past the paper; 0, the paper's "execute the best grasp", by
  /// default): the first verify_top ranked grasps are each tried, lift test only, on a proxy
  /// body guessed from the trial's cloud (objects::proxy_from_cloud with `proxy`), in rank
  /// order, and the first that lifts the proxy is executed; if none does, the best is. The
  /// proxy trials use `trial` without its disturbances; the error of execution is not applied
  /// to them (it is the execution's). Capped by the ranked list's length (infer.top). A replay
  /// executes the kept plan (the verified choice) and runs no verification.
  int verify_top = 0;
  objects::ProxyOptions proxy;
  /// The verification's robustness (past the paper; see ProxyCheck and
  /// choose_on_proxy): each of the verify_top grasps is also tried on the proxy under
  /// verify.errors wrist errors, and the grasp that lifts it most often is executed. 0
  /// errors (the default) is the plain check above.
  ProxyCheck verify;
  /// Which ranked grasps the verification (and the audit) try (past the paper; 0, the best
  /// verify_top overall, by default): > 0 makes them the best verify_per_type grasps of each
  /// grasp type, in rank order (rank 0 first, up to verify_per_type × types grasps; verify_top
  /// and audit_top still cap how many are tried), inference then keeping every ranked grasp
  /// (infer.top is raised, which changes no ranking). The idea: across types the best five are
  /// usually one type (105 of 144 dev trials), so the verification cannot switch
  /// the type where the type is what fails. The record's rank stays the place in the full ranking.
  int verify_per_type = 0;
  /// The candidate audit (a diagnostic past the paper that changes no verdict; 0, off, by
  /// default): the first audit_top ranked grasps of each inferred trial (with verify_per_type:
  /// of its candidates, the best of each type), each as it would be executed, are also tried once, lift test only (`trial` without its disturbances, no error
  /// of execution), on the proxy guessed from the trial's cloud (as the verification builds it)
  /// and on the placed object itself; TrialRecord::candidates keeps the outcomes (audit_csv).
  /// It is what deciding a choice rule offline needs: every candidate's verdict on both bodies.
  /// Capped by the ranked list's length; not with replay_plans (a replay keeps one plan) or the
  /// random planner (it ranks nothing).
  int audit_top = 0;
  /// Local refinement on the proxy (past the paper; an experiment, 0 = off by default): the
  /// plan about to be executed (the verification's choice, else the best grasp) and six copies
  /// of it with the whole wrist trajectory moved by +-refine_offset_m along each axis of its
  /// final wrist frame (refinement_variants) are tried on the proxy the verification uses,
  /// each as planned and under refine.errors wrist errors of refine.error_m / error_rad
  /// (choose_on_proxy), and the one that lifts the proxy most often is executed, ties to the
  /// plan itself (so the trials stop at once if it lifts the proxy every time). The idea: a
  /// verdict often flips under millimetres, so prefer a plan whose neighbourhood
  /// lifts the guessed body. No proxy: no refinement. plans_out keeps the refined plan; a replay
  /// executes it and refines nothing. Not with the random planner.
  double refine_offset_m = 0.0;
  /// The refinement's turns (an experiment; 0, off, by default): > 0 appends six
  /// more variants, the plan turned by +-refine_turn_rad about the x, y, z axes of its final
  /// wrist frame about the final wrist position (refinement_variants), tried after the six
  /// moves (so a move that lifts the proxy every time still stops the search first). Needs
  /// refine_offset_m > 0; finite, in [0, pi).
  double refine_turn_rad = 0.0;
  /// The refinement's trials (2 wrist errors each; with refine.margin > 0, an
  /// experiment: a variant that lifts the proxy every time stops the search only if it held it
  /// within that margin, see ProxyCheck).
  ProxyCheck refine{2};
  void validate() const;
};

/// One lift-test outcome of the candidate audit (EvaluationOptions::audit_top): the trial's
/// success_lift, held, and its hold's maximum displacement and rotation (NaN where the hold
/// was not reached).
struct AuditOutcome {
  bool lift = false;
  bool held = false;
  double displacement_m = std::numeric_limits<double>::quiet_NaN();
  double rotation_deg = std::numeric_limits<double>::quiet_NaN();
};

/// One ranked grasp of a trial as the audit tried it.
struct CandidateRecord {
  int rank = 0;                 ///< its place in the ranking (0: the best; with verify_per_type not consecutive)
  std::string grasp_type;
  int example = -1;
  double likelihood = 0.0;      ///< Eq. 24
  bool proxy_made = false;      ///< false: the cloud made no proxy (proxy is then all false/NaN)
  AuditOutcome proxy;           ///< on the proxy guessed from the cloud
  AuditOutcome object;          ///< on the placed object itself
};

/// The outcome of one trial (one row of results.csv).
struct TrialRecord {
  std::string object;
  int placement = 0;
  double azimuth_deg = 0.0;     ///< the object's turn about the vertical
  double shift_x_m = 0.0, shift_y_m = 0.0;
  double coverage = 0.0;
  std::size_t cloud_points = 0;
  std::size_t grasps = 0;        ///< ranked grasps found
  std::string grasp_type;        ///< "" when no grasp was found
  int example = -1;
  double likelihood = 0.0;       ///< normalised log-likelihood (Eq. 24) of the executed grasp
  bool success_lift = false;
  bool success_strict = false;
  double displacement_m = 0.0;
  double rotation_deg = 0.0;
  /// The trial's `held` diagnostic (sim/trial.hpp: lifted, then held within the limits over the hold,
  /// re-seating during the lift allowed) and the re-seat (NaN if the hold was not reached).
  bool held = false;
  double seat_displacement_m = std::numeric_limits<double>::quiet_NaN();
  double seat_rotation_deg = std::numeric_limits<double>::quiet_NaN();
  std::string reason;            ///< why the trial failed ("" on strict success)
  double infer_s = 0.0;           ///< planning, the verification included (the candidate audit not)
  double trial_s = 0.0;
  /// The verification step (EvaluationOptions::verify_top): the executed grasp's place in the
  /// ranking (0: the best), how many grasps were tried on the proxy (it stops at the first
  /// that lifts it), whether the executed one lifted it (1) or none did (0), and its wall time.
  /// 0, 0, 0 without verification. With EvaluationOptions::verify.errors > 0, proxy_tried
  /// counts trials (each grasp up to 1 + errors) and proxy_lifted is the executed grasp's
  /// score (how many of its proxy trials lifted it, 0 when none of any grasp did).
  int rank = 0;
  int proxy_tried = 0;
  int proxy_lifted = 0;
  double verify_s = 0.0;
  /// The local refinement (EvaluationOptions::refine_offset_m): which of refinement_variants was
  /// executed (0: the plan itself, also without refinement; 1..6: moved along +x, -x, +y, -y,
  /// +z, -z of its final wrist frame; 7..12, with refine_turn_rad: turned about +x, -x, +y,
  /// -y, +z, -z) and how many proxy trials it ran (its time is in verify_s).
  int refined = 0;
  int refine_tried = 0;
  /// The candidate audit's rows (EvaluationOptions::audit_top; empty without it), by rank.
  std::vector<CandidateRecord> candidates;
};

using Progress = std::function<void(const std::string&)>;

/// What one trial saw and did beyond its record (see "Scenes" in the header comment).
struct TrialDetail {
  objects::Object placed;          ///< the object at its placement (rest pose)
  cloud::CameraParams camera;      ///< the one view, aimed at the placed object
  cloud::PointCloud cloud;         ///< the sensed cloud, world frame
  bool executed = false;           ///< a grasp was planned and simulated (else the fields below are empty)
  std::string planner;             ///< "inference" or "random"
  sim::Grasp grasp;                ///< the executed plan
  /// The predicted equilibrium: for inference the ranked grasp's wrist pose and
  /// configuration h_c; for the random baseline the last wrist waypoint and the free-space
  /// configuration at the plan's last motor value.
  Pose world_T_wrist;
  Eigen::VectorXd configuration;
  /// The simulated trial; trial.trajectory holds its first and last simulated states (the
  /// last one shows where the hand was when a trial ended before the equilibrium).
  sim::TrialResult trial;
};

/// The verification step's choice (EvaluationOptions::verify_top): the first k of `grasps`
/// (each as it will be executed) tried in rank order on `proxy` (objects::proxy_from_cloud)
/// under `trial` with its disturbances off (the lift test), each once as planned and, with
/// `check.errors` = E > 0, E more times with a wrist error of exactly check.error_m and
/// check.error_rad (sim::random_wrist_error; grasp i's errors drawn in order from
/// errors.split(i)), then with check.light > 0 once more as planned on the light copy. A grasp's
/// score is how many of its check.trials() (1 + E without light) trials lifted the proxy; the
/// choice is the highest score, ties to the better rank (so with E = 0: the first that lifts
/// it), and the trials stop once a grasp scores check.trials(). nullopt when no trial lifted it.
/// With check.margin > 0 a grasp of that full score stops them only if its margin is below
/// check.margin, and one score's ties go to the smaller margin first (ProxyCheck).
struct ProxyChoice {
  std::optional<std::size_t> index;
  int score = 0;  ///< the chosen grasp's lifts (0 when none)
  int tried = 0;  ///< proxy trials run
  /// the chosen grasp's margin (ProxyCheck::margin: the worst of its trials'; +inf when one
  /// of them did not lift, NaN when none was chosen)
  double margin = std::numeric_limits<double>::quiet_NaN();
};
/// One proxy trial's outcome as choose_by_trials sees it: lifted, and its margin (ProxyCheck).
struct ProxyTrial {
  bool lift = false;
  double margin = std::numeric_limits<double>::infinity();
};
/// The margin of a lift test's verdict under `trial`'s limits (ProxyCheck::margin); +inf when
/// it did not lift.
double lift_margin(const sim::TrialResult& result, const sim::TrialOptions& trial);
/// choose_on_proxy's rule on given outcomes: grasps 0..k-1 in order, each by `per_grasp`
/// trials run(i, j), called in the order j = 0 (as planned), 1, ..., per_grasp - 1, with
/// ProxyCheck::margin `margin`; it stops as documented above. A grasp's last trials are also
/// skipped once it can no longer be chosen (even if they all lifted it would not beat the best
/// so far: a lower score, or the same score, which goes to the better rank, or with margin > 0
/// to a margin no larger): the same choice for fewer trials, `tried` counting those run.
/// choose_on_proxy is this with run = a proxy trial.
ProxyChoice choose_by_trials(std::size_t k, int per_grasp, double margin,
                             const std::function<ProxyTrial(std::size_t, int)>& run);
ProxyChoice choose_on_proxy(const hand::HandModel& hand, const objects::Object& proxy, const std::vector<sim::Grasp>& grasps,
                            std::size_t k, sim::TrialOptions trial, const ProxyCheck& check = {}, const Rng& errors = Rng(0));

/// The local refinement's plans (EvaluationOptions::refine_offset_m, refine_turn_rad): `grasp`
/// itself, then `grasp` with its whole wrist trajectory moved (sim::with_wrist_error, no turn)
/// by +offset_m and -offset_m along the x, then y, then z axis of its final wrist frame; with
/// turn_rad > 0 six more, the trajectory turned (sim::with_wrist_error, no shift) by +turn_rad
/// and -turn_rad about the x, then y, then z axis of that frame, about the final wrist
/// position (7 variants, or 13). Throws std::invalid_argument for an invalid grasp, an offset
/// that is not finite and >= 0, or a turn that is not finite and in [0, pi).
std::vector<sim::Grasp> refinement_variants(const sim::Grasp& grasp, double offset_m, double turn_rad = 0.0);

/// refinement_variants' indices: 1..kRefinementMoves are the moves, the turns follow up to
/// kMaxRefinementVariant; refinement_variant_name gives the names by index ("the plan itself",
/// "+x", …, "-z", "+rx", …, "-rz").
inline constexpr int kRefinementMoves = 6;
inline constexpr int kMaxRefinementVariant = 2 * kRefinementMoves;
const char* refinement_variant_name(int index);

/// The object at placement k (see the header comment), its azimuth (deg) and shift (m).
objects::Object place_object(const objects::Object& object, int placement, std::uint64_t seed, double* azimuth_deg = nullptr,
                             Eigen::Vector2d* shift = nullptr);

/// The random-grasp baseline's plan for a cloud (see the header comment).
sim::Grasp random_grasp(const hand::HandModel& hand, const cloud::PointCloud& cloud, Rng& rng);

/// One trial of `object` at `placement`. With `detail`, also what the trial saw and did.
TrialRecord run_placement(const learn::GraspModels& models, const hand::HandModel& hand, const objects::Object& object,
                          int placement, const EvaluationOptions& options, const Progress& progress = {},
                          TrialDetail* detail = nullptr);

/// Called after each trial with its record and detail (e.g. to write its scene).
using TrialObserver = std::function<void(const TrialRecord&, const TrialDetail&)>;

/// Every object at every placement, objects in order, `options.jobs` at a time. `observer`,
/// if set, sees every trial, in that order, from the calling thread; `progress` may be
/// called from worker threads (one call at a time). An exception in a trial stops the
/// remaining ones and is rethrown.
std::vector<TrialRecord> evaluate(const learn::GraspModels& models, const hand::HandModel& hand,
                                  const std::vector<objects::Object>& objects, const EvaluationOptions& options,
                                  const Progress& progress = {}, const TrialObserver& observer = {});

/// results.csv: header `object,placement,azimuth_deg,shift_x_m,shift_y_m,coverage,
/// cloud_points,grasps,grasp_type,example,likelihood,success_lift,success_strict,
/// displacement_m,rotation_deg,reason,infer_s,trial_s,held,seat_displacement_m,
/// seat_rotation_deg,rank,proxy_tried,proxy_lifted,verify_s,refined,refine_tried` (successes and held 1/0; empty
/// where undefined; the diagnostic and verification columns last, so readers of the older
/// header keep working).
std::string records_csv(const std::vector<TrialRecord>& records);

/// audit.csv: one row per audited candidate, trials in order, header `object,placement,rank,
/// executed,grasp_type,example,likelihood,proxy_made,proxy_lift,proxy_held,
/// proxy_displacement_m,proxy_rotation_deg,object_lift,object_held,object_displacement_m,
/// object_rotation_deg` (executed: the trial executed this rank; booleans 1/0; NaN empty).
std::string audit_csv(const std::vector<TrialRecord>& records);

/// Successes over trials with the 95 % Wilson score interval.
struct Rate {
  int successes = 0;
  int trials = 0;
  double rate = 0.0, low = 0.0, high = 0.0;
};
Rate wilson(int successes, int trials, double z = 1.959963984540054);
Rate lift_rate(const std::vector<TrialRecord>& records);
Rate strict_rate(const std::vector<TrialRecord>& records);
/// The `held` diagnostic's rate (not a verdict of the protocol).
Rate held_rate(const std::vector<TrialRecord>& records);

/// Model ablations (paper claims ii and iii): keep only the first trajectory of every
/// bundle; keep only the first example of every grasp type.
learn::GraspModels single_trajectory(const learn::GraspModels& models);
learn::GraspModels single_example(const learn::GraspModels& models);

// --- scenes -------------------------------------------------------------------------------

struct SceneOptions {
  std::size_t max_cloud_points = 3000;     ///< the cloud is subsampled evenly to at most this
  int hand_segments = 10;                  ///< hand::collision_mesh's divisions of round shapes
  std::size_t max_object_triangles = 1500; ///< the object mesh is simplified to at most this
  void validate() const;
};

/// A picture-ready trial, world frame throughout (metres).
struct Scene {
  std::string object;
  int placement = 0;
  std::uint64_t seed = 0;
  std::string planner;                  ///< "inference", "random"
  Eigen::Vector3d camera_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d camera_target = Eigen::Vector3d::Zero();
  double camera_fov_y_deg = 45.0;
  int camera_width = 320, camera_height = 240;
  std::size_t cloud_points_total = 0;
  std::vector<std::size_t> cloud_indices;   ///< subsample_indices of the cloud
  std::vector<Eigen::Vector3d> cloud;       ///< cloud.points[cloud_indices[i]]
  Pose world_T_object_rest;                 ///< the placed object's pose (placed.table_T_object)
  cloud::TriangleMesh object_mesh;          ///< simplified, at the rest pose
  bool executed = false;
  std::string grasp_type;
  int example = -1;
  double likelihood = 0.0;
  Pose predicted_world_T_wrist;
  Eigen::VectorXd predicted_configuration;  ///< clamped into the joint limits
  hand::HandMesh predicted_hand;            ///< collision_mesh at the two above
  /// "equilibrium" (the trial's equilibrium state), "last state" (the trial ended before
  /// it: its last simulated state) or "" (no simulated state).
  std::string simulated_state;
  Pose simulated_world_T_wrist;
  Eigen::VectorXd simulated_configuration;
  Pose simulated_world_T_object;
  hand::HandMesh simulated_hand;
  // the verdict
  bool success_lift = false, success_strict = false;
  double displacement_m = 0.0, rotation_deg = 0.0;
  bool held = false;  ///< the trial's held diagnostic (not a verdict)
  std::string reason;
};

/// Indices of an even subsample of n items: all of them when n <= max, else
/// floor(i·n/max) for i = 0..max−1 (increasing, distinct, deterministic). max ≥ 1.
std::vector<std::size_t> subsample_indices(std::size_t n, std::size_t max);

/// Vertex clustering on a cubic grid: the cell doubles from 2 mm until at most
/// max_triangles non-degenerate, distinct triangles remain; each cell's vertex is the mean
/// of its vertices. Deterministic. The mesh itself when it is small enough already.
cloud::TriangleMesh simplify_mesh(const cloud::TriangleMesh& mesh, std::size_t max_triangles);

/// The scene of one trial (see "Scenes" in the header comment).
Scene make_scene(const hand::HandModel& hand, const TrialRecord& record, const TrialDetail& detail, std::uint64_t seed,
                 const SceneOptions& options = {});

/// The scene as JSON (format_version 1), coordinates rounded to 0.1 mm, angles of
/// quaternions to 1e-6, non-finite numbers as null:
///   {"format_version": 1, "object", "placement", "seed", "planner",
///    "camera": {"position": [x,y,z], "target": [x,y,z], "fov_y_deg", "width", "height"},
///    "cloud": {"points_total": N, "points": [x0,y0,z0, x1,...]},          // flat
///    "object_mesh": {"world_T_object": [x,y,z,qw,qx,qy,qz], "vertices": [flat], "triangles": [flat]},
///    "grasp": null | {"type", "example", "likelihood", "world_T_wrist": [..7], "configuration": [..D],
///                     "hand_mesh": {"vertices": [flat], "triangles": [flat], "triangle_link": [..]}},
///    "simulated": null | {"state": "equilibrium" | "last state", "world_T_wrist", "configuration",
///                         "world_T_object", "hand_mesh"},
///    "verdict": {"success_lift", "success_strict", "displacement_m", "rotation_deg", "held", "reason"}
///               (held: the trial's diagnostic beside the verdicts, sim/trial.hpp),
///    "link_names": [...]}
std::string scene_json(const Scene& scene, const hand::HandModel& hand);

/// "<object>__p<placement>.json", the object's name reduced to [A-Za-z0-9_.-] (its file
/// name only, when it is a path).
std::string scene_file_name(const std::string& object, int placement);

/// One trial's plan as EvaluationOptions::plans_out keeps it, JSON (format_version 1):
/// "object", "placement", "seed", "planner", "grasps" (how many were ranked), "reason" (why
/// there is no plan, else ""), "grasp_type", "example", "likelihood", "predicted"
/// ({"world_T_wrist": [x y z qw qx qy qz], "configuration": [...]}) and "plan" (a grasp plan,
/// sim/grasp_plan.hpp, holding the executed grasp with the RECORDED motor signal, or none),
/// and "verification" ({"rank", "proxy_tried", "proxy_lifted"}; optional on reading: plans
/// kept before it existed had no verification, 0, 0, 0), and "refinement" ({"refined",
/// "refine_tried"}, EvaluationOptions::refine_offset_m; optional on reading: 0, 0).
struct PlanRecord {
  std::string object;
  int placement = 0;
  std::uint64_t seed = 0;
  std::string planner;
  std::size_t grasps = 0;
  std::string reason;
  std::string grasp_type;
  int example = -1;
  double likelihood = 0.0;
  Pose predicted_world_T_wrist;
  Eigen::VectorXd predicted_configuration;
  std::optional<sim::Grasp> grasp;
  int rank = 0;          ///< TrialRecord::rank, proxy_tried, proxy_lifted (the verification step)
  int proxy_tried = 0;
  int proxy_lifted = 0;
  int refined = 0;       ///< TrialRecord::refined, refine_tried (the local refinement)
  int refine_tried = 0;
};
std::string plan_record_json(const PlanRecord& record);
/// Parses plan_record_json's output; std::invalid_argument naming `name` for bad content.
PlanRecord parse_plan_record(const std::string& json_text, const std::string& name);

}  // namespace basin::eval

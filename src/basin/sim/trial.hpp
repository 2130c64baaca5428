// basin/sim/trial.hpp — one grasp trial: approach, close, settle, lift, hold, disturb.
//
// The protocol (DESIGN.md "Grasp trial protocol", after DexGraspBench/BODex):
//   1. approach  t ∈ [0, T]: the wrist follows the plan's wrist trajectory and the motor its
//                motor trajectory (T = Grasp::duration()); the object starts at its rest
//                pose on the table, the hand at the first wrist pose with the free-space
//                configuration of the first motor value;
//   2. close     `close_duration`: the wrist holds, σ ramps linearly to `close_motor`
//                (default 1, fully closed); then, if `squeeze_duration` > 0, the squeeze
//                (Simulation::set_squeeze) ramps 0 → 1 over that time: the motor drives on
//                until the tendon pulls at its cap λ_max, as a position-controlled motor
//                commanded to close fully on an object ends at its current limit (the
//                series-elastic tendon alone leaves a blocked hand at λ₁ + k_t·deficit);
//                it stays on through every later phase. 0 (the default): no squeeze;
//   3. settle    `settle_duration`: everything holds. The state at its end is the
//                EQUILIBRIUM: wrist pose, configuration q, motor, contacts per link, object
//                pose; the object's pose relative to the wrist there is the reference;
//   4. lift      `lift_duration`: the wrist rises by `lift_height` along world +z with a
//                smooth (3s² − 2s³) profile, the table stays;
//   5. hold      `hold_duration`: the wrist holds;
//   6. disturb   forces equal to the object's weight m·g along +x, −x, +y, −y, +z, −z
//                (world frame, at the centre of mass), `disturbance_duration` each, in turn.
// Measures (relative to the palm, i.e. the wrist frame, against the equilibrium reference):
// displacement = distance the object's centre of mass moved in the wrist frame, rotation =
// angle between the object's orientations in the wrist frame, each the maximum over the
// samples of a phase (every step).
//   * success_lift:   during the hold, displacement < max_displacement (5 cm) and rotation
//                     < max_rotation_deg (15°). (Slip during the lift shows at the hold's
//                     first step; a dropped object stays behind on the table and fails.)
//   * success_strict: success_lift and, under each of the six disturbances, the same.
//   * held (a diagnostic beside the verdicts, not part of the protocol): the object came up
//                     with the hand (its centre of mass ends the hold at least half of
//                     `lift_height` above where it was at the equilibrium) and, relative to
//                     the palm, moved < max_displacement and turned < max_rotation_deg over
//                     the hold itself, measured from its pose in the hand when the hold
//                     began. So an object that re-seats in the hand while the lift takes the
//                     table's support away, and is then held still, is held but fails
//                     success_lift, whose reference is the equilibrium on the table. It is
//                     closer to what a real-robot trial judges (was the object lifted and
//                     held? the paper does not define its criterion); seat_displacement_m / seat_rotation_deg give the re-seat (the
//                     object's motion relative to the palm from the equilibrium to the hold's
//                     start). Computing it never changes the verdicts or displacement_m /
//                     rotation_deg: with stop_on_failure the hold goes on after success_lift
//                     has failed only while the motion since the hold's start stays within
//                     the limits (so an object left on the table costs the hold until the
//                     rest rule ends it: the whole 2 s without the rule), and
//                     those two maxima stay at their values when success_lift failed.
// `reason` is empty when success_strict holds; else it names the first failure (an
// instability from the simulator, "moved 7.2 cm during the hold", "disturbance -y: turned
// 21 deg", ...). With stop_on_failure the trial ends at the first failed criterion (the
// remaining phases are not run; disturbances not run are not listed).
//
// The rest rule (TrialOptions::rest, on by default) ends the hold and each disturbance
// early once hand and object are at rest and no verdict can change any more (RestRule).
//
// A trial uses no randomness: the same hand, object, grasp and options give the same
// result, bit for bit (apart from the wall times). Deterministic is not robust: on about one
// plan in eleven of the verdict-agreement set a 1 µm shift of the wrist trajectory, or the
// same contact problem solved with other rounding, changes a verdict (knife-edge grasps: a
// rotation near 15°, a drop or an instability a nudge brings or avoids); so any change to a
// step's arithmetic changes verdicts at that rate (docs/performance-trial.md, (g)).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/core/pose.hpp"
#include "basin/formats/grasp_plan.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/world.hpp"

namespace basin::sim {

enum class TrialPhase { kApproach = 0, kClose, kSettle, kLift, kHold, kDisturb };
inline constexpr int kNumTrialPhases = 6;
/// "approach", "close", "settle", "lift", "hold", "disturb".
const char* phase_name(TrialPhase phase);

/// The rest rule: a shortcut that ends the hold and each disturbance before its duration
/// once the outcome is settled. The protocol's durations stay what they are; a phase ends
/// early only when (1) hand and object have been at rest relative to the palm for `window`
/// seconds — over this phase's last window every step's object position (its centre of
/// mass) and orientation in the wrist frame and every joint angle stayed within
/// `position_tolerance`, `rotation_tolerance_deg` and `joint_tolerance` of the window's
/// first step (a contact's step-to-step chatter passes, a drift does not) — AND (2) no
/// criterion can change its verdict in the time left, were the object to keep drifting at
/// the fastest rate the window allows (twice a tolerance per window: drift_rate_m(),
/// drift_rate_deg()): each maximum measured so far (displacement, rotation; for `held`
/// also those from the hold's start and the rise of the centre of mass) plus rate × time
/// left stays on its side of the limit. During the hold and the disturbances the inputs
/// (wrist, motor, force) are constant, so a state at rest stays at rest. The measures
/// reported are the maxima over the steps run: they differ from the full phase's by at most
/// rate × time left (6 mm and 6 degrees over a whole 2 s phase at the defaults), and only if
/// the object creeps. docs/performance-trial.md gives the argument and the verdict-agreement
/// figures.
struct RestRule {
  bool enabled = true;
  double window = 0.2;                  ///< s
  double position_tolerance = 3e-4;     ///< m, the object's centre of mass in the wrist frame
  double rotation_tolerance_deg = 0.3;  ///< degrees, the object's orientation in the wrist frame
  double joint_tolerance = 1e-2;        ///< rad, every joint angle
  /// The fastest drift the window lets through: 2 × tolerance / window (m/s, deg/s).
  double drift_rate_m() const { return 2.0 * position_tolerance / window; }
  double drift_rate_deg() const { return 2.0 * rotation_tolerance_deg / window; }
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// The rest rule's detector: fed one sample per step (the object's centre of mass and
/// orientation in the wrist frame, the configuration), it holds the window's first sample
/// (the anchor) and counts the steps since; a sample outside the tolerances of the anchor
/// becomes the new anchor. A pure function of the series it is fed.
class RestDetector {
 public:
  RestDetector(const RestRule& rule, double time_step);
  /// Starts a new phase (the next sample is the anchor).
  void reset() { count_ = -1; }
  /// Feeds one step's sample; returns at_rest(). A non-finite sample is never at rest.
  bool update(const Eigen::Vector3d& wrist_p_com, const Eigen::Quaterniond& wrist_R_object, const Eigen::VectorXd& q);
  /// The last `window` seconds of steps (at least one step) all lay within the tolerances
  /// of the anchor.
  bool at_rest() const { return count_ >= window_steps_; }
  /// Steps since the anchor (-1 before the first sample).
  long quiet_steps() const { return count_; }
  long window_steps() const { return window_steps_; }
  /// Whether a maximum now at `value`, growing at most `rate` per second over `remaining_s`,
  /// stays below `limit` (the criteria fail at >= limit).
  static bool stays_below(double value, double rate, double remaining_s, double limit) {
    return value + rate * remaining_s < limit;
  }

 private:
  RestRule rule_;
  long window_steps_ = 1;
  long count_ = -1;
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond r0_ = Eigen::Quaterniond::Identity();
  Eigen::VectorXd q0_;
};

struct TrialOptions {
  WorldOptions world;
  /// The shortcut of the hold and the disturbances (RestRule); enabled = false runs every
  /// phase for its full duration.
  RestRule rest;
  double close_duration = 0.5;       ///< s
  double close_motor = 1.0;          ///< σ the close phase ramps to (1: fully closed)
  double squeeze_duration = 0.0;     ///< s, the squeeze's ramp at the close phase's end; 0: none
  double settle_duration = 0.5;      ///< s
  double lift_height = 0.2;          ///< m
  double lift_duration = 1.0;        ///< s
  double hold_duration = 2.0;        ///< s
  bool disturbances = true;          ///< run phase 6
  double disturbance_duration = 2.0; ///< s, each of six
  double max_displacement = 0.05;    ///< m
  double max_rotation_deg = 15.0;    ///< degrees
  /// End after this phase (kSettle: approach + close + settle only, no verdict on holding).
  TrialPhase last_phase = TrialPhase::kDisturb;
  bool stop_on_failure = true;
  /// s between recorded samples (rounded to whole steps); 0 records nothing.
  double record_interval = 0.01;

  /// Throws std::invalid_argument naming the bad field (also validates `world`).
  void validate() const;
};

struct TrialSample {
  double t = 0.0;
  TrialPhase phase = TrialPhase::kApproach;
  Pose world_T_wrist;
  Eigen::VectorXd configuration;
  double motor = 0.0;
  double tension = 0.0;
  Pose world_T_object;
};

struct EquilibriumState {
  bool valid = false;   ///< the trial reached the end of settling
  double t = 0.0;
  Pose world_T_wrist;
  Eigen::VectorXd configuration;   ///< q, HandModel coordinate order
  double motor = 0.0;
  std::vector<int> contacts_per_link;  ///< object contacts per hand link (HandModel order)
  Pose world_T_object;
  Pose wrist_T_object;
};

struct DisturbanceResult {
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< unit, world frame
  double displacement_m = 0.0;
  double rotation_deg = 0.0;
  bool success = false;
  long steps = 0;            ///< steps run (fewer than its duration's when it ended early)
  double wall_time_s = 0.0;
};

struct TrialResult {
  bool stable = true;          ///< no instability was detected
  std::string reason;          ///< empty iff success_strict (see the header comment)
  bool success_lift = false;
  bool success_strict = false;
  /// Maximum displacement (m) and rotation (deg) during the hold; NaN if the hold was not run.
  double displacement_m = std::numeric_limits<double>::quiet_NaN();
  double rotation_deg = std::numeric_limits<double>::quiet_NaN();
  /// The diagnostic of the header comment; false if the hold was not run or the simulation
  /// was unstable.
  bool held = false;
  /// The object's motion relative to the palm from the equilibrium to the start of the hold
  /// (what the lift did); NaN if the hold was not reached.
  double seat_displacement_m = std::numeric_limits<double>::quiet_NaN();
  double seat_rotation_deg = std::numeric_limits<double>::quiet_NaN();
  std::vector<DisturbanceResult> disturbances;
  EquilibriumState equilibrium;
  std::vector<TrialSample> trajectory;  ///< every record_interval, plus the first and last states
  TrialPhase last_phase_run = TrialPhase::kApproach;
  long steps = 0;
  double simulated_time_s = 0.0;
  double wall_time_s = 0.0;
  double phase_wall_time_s[kNumTrialPhases] = {0, 0, 0, 0, 0, 0};
  long phase_steps[kNumTrialPhases] = {0, 0, 0, 0, 0, 0};
  /// Contact joints created over each phase's steps (ContactSummary: hand–object, hand–table,
  /// object–table, obstacles), for the profile of where a trial's time goes: the cost of a
  /// step grows with its contacts (world.hpp).
  long phase_contacts[kNumTrialPhases] = {0, 0, 0, 0, 0, 0};
  /// Phases (the hold, each disturbance) the rest rule ended before their duration.
  int ended_at_rest = 0;
};

/// Runs one trial (see the header comment). Throws std::invalid_argument for bad options or
/// an invalid grasp; never for what happens in the simulation.
TrialResult run_trial(const hand::HandModel& hand, const objects::Object& object, const formats::Grasp& grasp,
                      const TrialOptions& options = {});

/// The verdict as JSON (format_version 1): success_lift, success_strict, displacement_m,
/// rotation_deg, held, seat_displacement_m, seat_rotation_deg, reason, stable, disturbances,
/// equilibrium (wrist pose, configuration by joint name, motor, contacts by link name, object
/// pose), steps, times. NaN → null.
std::string trial_to_json(const TrialResult& result, const hand::HandModel& hand, const std::string& object_name,
                          const std::string& grasp_type, int grasp_index);

/// The recorded trajectory as CSV: t, phase, wrist x y z qw qx qy qz, one column per joint
/// (named), motor, tension, object x y z qw qx qy qz. Written atomically (FileError).
void write_trial_csv(const std::string& path, const TrialResult& result, const hand::HandModel& hand);

}  // namespace basin::sim

// basin/sim/teacher.hpp — the scripted teacher that makes the demonstration set.
//
// The paper's operator guided the simulated hand to a "nice" grasp (Sec. V). Here a script
// stands in: for each grasp type it knows a family of grasps relative to the training
// object, and three examples per type (different places along the rim or the handle,
// different orientations):
//   * rim    (colander): the palm above and outside the rim, the fingers pointing inwards
//            over it, so that closing hooks them over the lip INTO the bowl, the thumb
//            outside under the lip. Places φ = 90°, 150°, 270° around the rim (the side
//            handles are at 0° and 180°), tilts 0°, 30°, 0° of the finger direction below
//            the horizontal, the lip 19 cm along the fingers' direction from the wrist.
//            (A third example at φ = 225° with the lip at 17 cm dropped the colander in
//            every variant and was replaced.)
//   * pinch  (colander): the palm down above the rim, the fingers pointing outwards over it
//            and the hand turned 50° about its palm normal, so that the lip crosses the hand
//            diagonally: the four fingers beyond the lip hook over it to the OUTSIDE, the
//            thumb's side of the hand lies over the bowl and the thumb closes INSIDE the
//            wall (the wall pinched between the thumb inside and the fingers outside). The
//            finger direction tilted 10° below the horizontal, the lip 17.5 cm along it from
//            the wrist and 3–3.5 cm below the palm; places φ = 60°, 210°, 300°. (The earlier
//            family — the lip straight across the fingers, the thumb beside them — held, but
//            its thumb ended on or outside the lip with the colander tilted ~20°; turns of
//            20–35° left the thumb on the lip, 40–50° at zero tilt held in few places.)
// Side rule (rim_sides_ok): an example and every kept trajectory must end with the distal
// links on the type's sides of the colander's wall — pinch: the thumb inside, the fingers
// outside; rim: the fingers inside, the thumb outside.
//   * handle (saucepan): a power grasp across the handle, palm down onto it, 6, 9 and
//            12 cm along its straight part, rolled 0°, +15°, −15° about the handle.
// Each example's target is the equilibrium reached by a nominal reach (straight down onto
// the target from `approach_distance` above, the motor closing in the last 30 % of the
// reach, then the trial's close and settle). If the nominal trial does not pass (lift test,
// see trial.hpp, and the side rule below), a few nudged targets (±1 cm along the fingers, ±5 mm along the palm
// normal) are tried in a fixed order, and the first that passes is the example.
//
// The bundle (the attractor basin of Fig. 4): reaches from perturbed start poses, simulated
// until `trajectories` are kept (the nominal reach counts) or `max_tries` were tried — the approach direction turned by up to `direction_noise_deg`, the start distance
// in [0.6, 1.2]·approach_distance, the start orientation turned by up to
// `rotation_noise_deg`, the reach lasting [0.8, 1.25]·approach_duration, the motor starting
// to close at [0.55, 0.8] of the reach and reaching [0.3, 0.6] at its end — all ending at
// the example's target wrist pose, then closed and settled like the example. A trajectory is
// KEPT when its trial passes the lift test and the side rule, and its equilibrium matches the example's:
//   * the sets of links in contact with the object overlap (Jaccard index ≥ `min_contact_overlap`);
//   * every configuration coordinate within `max_configuration_difference` (rad) of the example's.
// Kept trajectories are resampled to `waypoints` samples evenly spaced in time, from t = 0
// to the equilibrium.
//
// Re-aiming (`re_aims`, off by default): the equilibrium is where the closing LEFT the
// object, which can be centimetres from where the hand arrived (the shipped set's closings
// moved the colander 45-52 mm in the wrist frame in the rim examples, 18-27 mm in pinch,
// 7-34 mm in handle). The models learn the equilibrium relation, and a plan arrives at that
// relation with the object at rest before closing; so on the training object itself a plan
// starts its closing where the demonstration did not. A re-aimed example is demonstrated
// from its own equilibrium relation instead (a fixed-point step: arrive where the grasp
// ends), so that arrival and equilibrium agree as far as the closing allows. The bundle is
// then made around the last accepted target.
//
// Randomness: one Rng per example, Rng(seed).split(example number), drawn in a fixed
// order; the simulator is deterministic, so the same seed gives the same set, bit for bit.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "basin/cloud/mesh.hpp"
#include "basin/core/pose.hpp"
#include "basin/core/rng.hpp"
#include "basin/formats/demo_set.hpp"
#include "basin/formats/grasp_plan.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/trial.hpp"

namespace basin::sim {

struct TeacherOptions {
  int trajectories = 10;               ///< reaches kept per example (the nominal one included)
  int max_tries = 24;                  ///< perturbed reaches simulated at most per example
  int waypoints = 20;                  ///< samples per kept trajectory
  double approach_distance = 0.07;     ///< m, nominal start above the target
  double approach_duration = 1.0;      ///< s, nominal reach
  double direction_noise_deg = 20.0;
  double rotation_noise_deg = 10.0;
  double min_contact_overlap = 0.5;
  double max_configuration_difference = 0.45;  ///< rad
  /// Re-aims (0: none, the shipped set). After the example's nominal reach passes, its
  /// target is moved to the equilibrium relation it produced (the wrist put where it ended
  /// relative to the object, the object at rest) and the nominal reach is run again, up to
  /// `re_aims` times; a re-aimed target is taken only if its trial passes (lift test, side
  /// rule) and the object moves less while the hand closes than under the target before it
  /// (object_motion_m). See the header comment, "Re-aiming".
  int re_aims = 0;
  /// Trial settings for every reach (default: a 1 s hold instead of 2 s, no disturbances,
  /// stop at the first failure — the demonstration set's tests re-run the examples with
  /// the full protocol).
  TrialOptions trial = default_trial();
  /// Views of each training object's cloud and the thinning voxel.
  /// Examples demonstrated in parallel by demonstrate_all (each has its own Rng and world,
  /// so the result does not depend on it).
  int threads = 1;
  int cloud_views = 3;
  double cloud_voxel = 0.004;  ///< m
  /// How the training objects' simulator shapes are built (their walls' box width).
  objects::CatalogueOptions catalogue;

  static TrialOptions default_trial() {
    TrialOptions t;
    t.hold_duration = 1.0;
    t.disturbances = false;
    t.stop_on_failure = true;
    t.record_interval = 0.01;
    return t;
  }
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// One example's target as the teacher designs it (before simulation).
struct TeacherTarget {
  std::string type;
  int index = 0;
  std::string object;
  Pose world_T_wrist;                 ///< where the reach ends
  Eigen::Vector3d approach_direction; ///< unit, world: the start lies along it from the target
};

/// The nine nominal targets (3 types × 3), in the order rim 0–2, pinch 0–2, handle 0–2.
std::vector<TeacherTarget> teacher_targets();

/// The nudged variants of a target tried after it, in order (the target itself first).
std::vector<TeacherTarget> target_variants(const TeacherTarget& target);

/// The straight reach of a target: from target + distance·direction to the target in
/// `duration` s, the motor 0 until 70 % of it and `sigma_end` at its end.
formats::Grasp reach_grasp(const TeacherTarget& target, double distance, double duration, double sigma_end = 0.5);

/// Progress messages (one line each, no newline).
using Progress = std::function<void(const std::string&)>;

/// Demonstrates one example: the target (or its first passing variant) and its bundle.
/// `example` is false-valued (tried = 0, empty bundle) if no variant passes.
formats::DemoExample demonstrate_example(const hand::HandModel& hand, const objects::Object& object, const TeacherTarget& target,
                                const TeacherOptions& options, Rng& rng, const Progress& progress = {});

/// The colander's wall at the top of the bowl (catalogue recipe: bowl midline radius
/// 0.105 m, wall 3 mm): its inner and outer radius, m, about the object's z axis.
inline constexpr double kColanderRimInnerRadius = 0.1035;
inline constexpr double kColanderRimOuterRadius = 0.1065;

/// Where the distal links sit relative to the colander's axis at an equilibrium: the
/// radial distance (m, in the object frame, from its z axis) of the centre of the first
/// collision shape of `thumb_distal`, `index_distal`, `middle_distal`, `ring_distal`,
/// `little_distal` (the link origin if it has none), with the hand at object_T_wrist and
/// configuration q (clamped to the limits). Throws std::invalid_argument if the hand has no
/// such link or q has the wrong size.
struct RimSides {
  double thumb_radius = 0.0;
  std::vector<double> finger_radius;  ///< index, middle, ring, little
};
RimSides rim_sides(const hand::HandModel& hand, const Pose& object_T_wrist, const Eigen::VectorXd& q);

/// The grasp type's side rule (paper, Sec. V: "in the pinch grasp, the thumb goes inside
/// whereas in the rim grasp, the fingers go inside"):
///   * "pinch": thumb_radius < kColanderRimInnerRadius and every finger_radius > kColanderRimOuterRadius;
///   * "rim":   every finger_radius < kColanderRimInnerRadius and thumb_radius > kColanderRimOuterRadius;
///   * other types: always true.
/// On false, `why` (if given) names the first link on the wrong side.
bool rim_sides_ok(const std::string& type, const RimSides& sides, std::string* why = nullptr);

/// Whether a trial's equilibrium matches an example's (the keep rule above).
bool equilibrium_matches(const TeacherOptions& options, const hand::HandModel& hand, const formats::DemoExample& example,
                         const EquilibriumState& equilibrium);

/// View k of `views` of a training object at its rest pose (azimuth 30° + k·360°/views,
/// elevation 40°, the sensor's defaults otherwise, aimed by objects::camera_looking_at),
/// thinned to one point per `voxel` (0: no thinning); the viewpoint is that view's camera.
cloud::PointCloud training_cloud_view(const objects::Object& object, int k, int views, double voxel, Rng& rng);

/// How far the closing moved the object: the largest distance (m) any vertex of its mesh
/// moved between `world_T_object_rest` and `world_T_object` (both world frame).
double object_motion_m(const objects::Object& object, const Pose& world_T_object_rest, const Pose& world_T_object);

/// The whole set: every example of teacher_targets(), with the hand's names filled in
/// (clouds are listed by `basin demonstrate`, which writes them).
formats::DemoSet demonstrate_all(const hand::HandModel& hand, const TeacherOptions& options, std::uint64_t seed,
                        const Progress& progress = {});

}  // namespace basin::sim

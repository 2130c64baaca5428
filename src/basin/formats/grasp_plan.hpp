// basin/formats/grasp_plan.hpp — the grasp plan: what a trial executes.
//
// A grasp is the command sequence of Sec. VI.F of the paper: a wrist-pose trajectory and a
// motor-signal trajectory (the hand is underactuated: the configuration is not commanded).
// The inference stage writes plans; `basin execute` and run_trial (sim/trial.hpp) play them.
// The format needs no simulator, so inference links basin::formats and not basin::sim.
//
// File format (JSON, format_version 1). World frame, metres, seconds; the object is at its
// rest pose (Object::table_T_object) when the plan starts; quaternions are [w, x, y, z]:
//
//   {"format_version": 1,
//    "grasps": [
//      {"type": "rim",                                   // "rim", "pinch", "handle" or any label
//       "wrist_trajectory": [{"t": 0.0, "position": [x, y, z], "quaternion": [w, x, y, z]}, ...],
//       "motor": [{"t": 0.0, "sigma": 0.0}, ...],        // σ ∈ [0, 1]: 0 open, 1 fully closed
//       // optional:
//       "object": "colander",                            // what it was planned for
//       "score": -12.5,                                  // e.g. the normalised log-likelihood
//       "configuration": [q0, ..., q18],                 // the predicted equilibrium configuration
//       "joint_names": ["thumb_abd_joint", ...],          // names of those values
//       "comment": "..."
//       ...                                              // any other field is kept verbatim
//      }, ...]}
//
// Rules: at least one wrist waypoint and one motor waypoint; times finite, ≥ 0 and strictly
// increasing within each trajectory; positions finite; quaternions of norm within 1e-3 of
// 1 (they are normalised on loading); σ finite in [0, 1]. Between waypoints the wrist
// position is interpolated linearly and its rotation by slerp (the shorter arc), σ
// linearly; before the first waypoint the first holds, after the last the last. The
// plan's duration is the later of the two trajectories' last times.
//
// Errors: a bad file → basin::FileError naming the file, the grasp index and the field;
// another format_version → FileError naming it.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "basin/core/pose.hpp"
#include "basin/core/rng.hpp"

namespace basin::formats {

inline constexpr int kGraspPlanFormatVersion = 1;

struct WristWaypoint {
  double t = 0.0;
  Pose world_T_wrist;
};

struct MotorWaypoint {
  double t = 0.0;
  double sigma = 0.0;
};

struct Grasp {
  std::string type;
  std::vector<WristWaypoint> wrist_trajectory;
  std::vector<MotorWaypoint> motor;
  // optional
  std::string object;
  bool has_score = false;
  double score = 0.0;
  Eigen::VectorXd configuration;         ///< empty if absent
  std::vector<std::string> joint_names;  ///< empty if absent
  std::string comment;
  /// Other fields, kept verbatim: (name, JSON text).
  std::vector<std::pair<std::string, std::string>> extra;

  /// The later of the two trajectories' last times (0 for single waypoints).
  double duration() const;
  /// Interpolated wrist pose at time t (see the header comment).
  Pose wrist_at(double t) const;
  /// Interpolated motor position at time t.
  double motor_at(double t) const;
  /// Throws std::invalid_argument naming the field if the rules above are broken.
  void validate() const;
};

struct GraspPlan {
  int format_version = kGraspPlanFormatVersion;
  std::vector<Grasp> grasps;
};

/// How an inferred grasp's motor signal is executed.
///  * kRecorded: the warped demonstration's motor signal as it is (Sec. VI.F: "the wrist pose
///    trajectory, and the motor signal trajectory").
///  * kCloseAfterArrival (basin's default, a deviation): the hand is held open (σ = 0) until
///    the wrist reaches its final pose — the first wrist waypoint within 1 mm and 0.01 rad of
///    the last — and from there the motor ramps linearly to the recorded final value at the
///    plan's end (the trial then closes it fully). The demonstrations pre-shape the hand during
///    the reach, and on a new object that pre-shaped hand meets the object before the wrist
///    arrives and pushes it (docs/decisions.md, the motor profile).
enum class MotorProfile { kRecorded, kCloseAfterArrival };
/// "recorded" | "after-arrival".
const char* to_string(MotorProfile profile);
/// Parses "recorded" | "after-arrival" (std::invalid_argument otherwise, naming the value).
MotorProfile motor_profile_from_string(const std::string& name);
/// `grasp` with its motor signal replaced per `profile` (same waypoint times). Throws
/// std::invalid_argument for an invalid grasp.
Grasp with_motor_profile(Grasp grasp, MotorProfile profile);

/// A rigid error of execution (an arm's or a calibration's): the whole wrist trajectory
/// moved by G = T(p_e + shift) R T(−p_e), i.e. turned by the rotation vector `rotation`
/// (world frame, rad) about the wrist's final position p_e, then shifted by `shift` (world,
/// m). The final wrist pose thus moves by exactly |shift| and turns by exactly |rotation|,
/// every waypoint keeps its relation to the others, and the motor signal is unchanged.
struct WristError {
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
};
/// `grasp` with `error` applied (see WristError). Throws std::invalid_argument for an
/// invalid grasp or a non-finite error.
Grasp with_wrist_error(Grasp grasp, const WristError& error);
/// An error of exactly `metres` and `radians` (both finite, ≥ 0) in directions drawn
/// uniformly from `rng` (shift direction, then rotation axis).
WristError random_wrist_error(double metres, double radians, Rng& rng);

/// Reads a plan (throws basin::FileError, see the header comment).
GraspPlan load_grasp_plan(const std::string& path);
/// Parses a plan from text; `name` stands for the file in error messages.
GraspPlan parse_grasp_plan(const std::string& json_text, const std::string& name = "<grasp plan>");
/// The plan as JSON text (17 significant digits: a round trip is exact).
std::string grasp_plan_to_json(const GraspPlan& plan);
/// Writes atomically. Throws std::invalid_argument for an invalid grasp, FileError on I/O.
void save_grasp_plan(const std::string& path, const GraspPlan& plan);

}  // namespace basin::formats

// basin/eval/experiment.hpp — the grasp-transfer experiment: sense → infer → choose → execute.
//
// One trial of an object at one placement (paper Sec. VII):
//   1. the object rests on the table at its rest pose; a camera takes ONE view of it
//      (cloud::sense, default table-top view aimed by objects::camera_looking_at);
//   2. inference on that cloud with the learned models (infer::infer): the ranked reachable
//      grasps over every grasp type (Eq. 24 ranking);
//   3. the choice after inference (choice::choose with EvaluationOptions::choice): the best
//      grasp, as in the paper, unless the verification, the refinement (basin's defaults in
//      the CLI, past the paper) or the candidate audit (a diagnostic) are asked for;
//   4. the chosen grasp's wrist trajectory and motor signal are executed in simulation
//      (sim::run_trial: approach, close, settle, lift 0.2 m, hold 2 s, six disturbances).
// The random-grasp baseline (baselines.hpp) replaces steps 2 and 3.
//
// Placements. Placement 0 is the object at its rest pose seen by the default view (the one
// whose coverage the catalogue checks). Placement k > 0 turns the object about the vertical
// by an azimuth drawn uniformly in [0°, 360°) and shifts it by up to ±2 cm in x and y, from
// the object's own stream Rng(seed).split(hash(name)).split(k); the same camera looks at it.
// So "N placements" means N poses, each seen once.
//
// Every random choice flows from options.seed, through the trial's stream
// Rng(seed).split(hash(name)).split(placement): sensing from split(0), planning from
// split(1), the error of execution from split(2), the refinement's wrist errors from
// split(4), the randomised judge's draw from split(5). The same seed gives the same records.
//
// What a trial saw and did can be asked for too (TrialDetail; scene.hpp makes pictures of
// it); asking changes no record.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/choice/options.hpp"
#include "basin/cloud/mesh.hpp"
#include "basin/cloud/sensor.hpp"
#include "basin/core/pose.hpp"
#include "basin/eval/records.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/infer/pipeline.hpp"
#include "basin/learn/grasp_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/judge.hpp"
#include "basin/sim/trial.hpp"

namespace basin::eval {

enum class Planner { kInference, kRandom };

struct EvaluationOptions {
  infer::InferOptions infer;
  sim::TrialOptions trial;
  cloud::CameraParams camera;  ///< the default view (azimuth/elevation replaced for k > 0)
  int placements = 1;
  std::uint64_t seed = 1;
  Planner planner = Planner::kInference;
  /// How the inferred grasp's motor signal is executed (formats::MotorProfile).
  formats::MotorProfile motor_profile = formats::MotorProfile::kCloseAfterArrival;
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
  /// sensing and the trial run as usual, inference and the choice do not (infer_s is 0; the
  /// record keeps the kept plan's verification and refinement). Each record must be for the
  /// same object, placement, seed and planner (else std::invalid_argument naming the file); a
  /// missing file is a FileError. The motor profile is applied to the recorded plan, so a
  /// replay may use another one. Empty: plan. Not with plans_out.
  std::string replay_plans;
  /// An error of execution (formats::WristError), off (0, 0) by default: each trial's plan is
  /// executed with its whole wrist trajectory moved by exactly wrist_error_m (m) and turned by
  /// wrist_error_rad (rad) about its final position, in directions drawn from a stream of
  /// (seed, object, placement, wrist_error_seed) that no other draw uses — so sensing and
  /// inference are unchanged, and a replay with another wrist_error_seed is another draw of
  /// the same size. The plan kept by plans_out is the one planned, without the error; the
  /// choice's proxy trials run without it (it is the execution's). What for: how sensitive a
  /// verdict is to the plan (docs/history.md).
  double wrist_error_m = 0.0;
  double wrist_error_rad = 0.0;
  std::uint64_t wrist_error_seed = 1;
  /// The randomised judge (sim/judge.hpp), on by default: every executed plan is executed a
  /// second time under physics and an error of execution drawn from `judge_ranges`, from a
  /// stream of (seed, object, placement) that no other draw uses (so a replay draws the same);
  /// the record's judged_* columns. The nominal trial (success_lift, success_strict, under
  /// `trial` and the optional wrist error above) and the choice's proxy trials never see the
  /// draw. Off: one trial per plan, the judged columns empty.
  bool judge = true;
  sim::JudgeRanges judge_ranges;
  /// The choice after inference (choice/options.hpp; all off by default: the paper's
  /// "execute the best grasp"): the verification, the candidate audit and the refinement on
  /// the proxy guessed from the trial's cloud, their trials under `trial`'s lift test. The
  /// audit not with replay_plans (a replay keeps one plan) or the random planner (it ranks
  /// nothing); the refinement not with the random planner.
  basin::choice::ChoiceOptions choice;
  /// Throws std::invalid_argument naming the field and the value.
  void validate() const;
};

using Progress = std::function<void(const std::string&)>;

/// What one trial saw and did beyond its record (scene.hpp makes a picture of it).
struct TrialDetail {
  objects::Object placed;          ///< the object at its placement (rest pose)
  cloud::CameraParams camera;      ///< the one view, aimed at the placed object
  cloud::PointCloud cloud;         ///< the sensed cloud, world frame
  bool executed = false;           ///< a grasp was planned and simulated (else the fields below are empty)
  std::string planner;             ///< "inference" or "random"
  formats::Grasp grasp;                ///< the executed plan
  /// The predicted equilibrium: for inference the ranked grasp's wrist pose and
  /// configuration h_c; for the random baseline the last wrist waypoint and the free-space
  /// configuration at the plan's last motor value.
  Pose world_T_wrist;
  Eigen::VectorXd configuration;
  /// The simulated trial; trial.trajectory holds its first and last simulated states (the
  /// last one shows where the hand was when a trial ended before the equilibrium).
  sim::TrialResult trial;
};

/// The object at placement k (see the header comment), its azimuth (deg) and shift (m).
objects::Object place_object(const objects::Object& object, int placement, std::uint64_t seed, double* azimuth_deg = nullptr,
                             Eigen::Vector2d* shift = nullptr);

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

}  // namespace basin::eval

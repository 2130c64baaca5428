// basin/eval/evaluation.hpp — the grasp-transfer experiment: sense → infer → execute.
//
// One trial of an object at one placement (paper Sec. VII):
//   1. the object rests on the table at its rest pose; a camera takes ONE view of it
//      (cloud::sense, default table-top view aimed by objects::camera_looking_at);
//   2. inference on that cloud with the learned models (infer::infer): the best reachable
//      grasp over every grasp type (Eq. 24 ranking);
//   3. that grasp's wrist trajectory and motor signal are executed in simulation
//      (sim::run_trial: approach, close, settle, lift 0.2 m, hold 2 s, six disturbances).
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
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "basin/cloud/sensor.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/infer/pipeline.hpp"
#include "basin/learn/grasp_model.hpp"
#include "basin/objects/object.hpp"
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
  void validate() const;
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
  std::string reason;            ///< why the trial failed ("" on strict success)
  double infer_s = 0.0;
  double trial_s = 0.0;
};

using Progress = std::function<void(const std::string&)>;

/// The object at placement k (see the header comment), its azimuth (deg) and shift (m).
objects::Object place_object(const objects::Object& object, int placement, std::uint64_t seed, double* azimuth_deg = nullptr,
                             Eigen::Vector2d* shift = nullptr);

/// The random-grasp baseline's plan for a cloud (see the header comment).
sim::Grasp random_grasp(const hand::HandModel& hand, const cloud::PointCloud& cloud, Rng& rng);

/// One trial of `object` at `placement`.
TrialRecord run_placement(const learn::GraspModels& models, const hand::HandModel& hand, const objects::Object& object,
                          int placement, const EvaluationOptions& options, const Progress& progress = {});

/// Every object at every placement, objects in order.
std::vector<TrialRecord> evaluate(const learn::GraspModels& models, const hand::HandModel& hand,
                                  const std::vector<objects::Object>& objects, const EvaluationOptions& options,
                                  const Progress& progress = {});

/// results.csv: header `object,placement,azimuth_deg,shift_x_m,shift_y_m,coverage,
/// cloud_points,grasps,grasp_type,example,likelihood,success_lift,success_strict,
/// displacement_m,rotation_deg,reason,infer_s,trial_s` (successes 1/0; empty where undefined).
std::string records_csv(const std::vector<TrialRecord>& records);

/// Successes over trials with the 95 % Wilson score interval.
struct Rate {
  int successes = 0;
  int trials = 0;
  double rate = 0.0, low = 0.0, high = 0.0;
};
Rate wilson(int successes, int trials, double z = 1.959963984540054);
Rate lift_rate(const std::vector<TrialRecord>& records);
Rate strict_rate(const std::vector<TrialRecord>& records);

/// Model ablations (paper claims ii and iii): keep only the first trajectory of every
/// bundle; keep only the first example of every grasp type.
learn::GraspModels single_trajectory(const learn::GraspModels& models);
learn::GraspModels single_example(const learn::GraspModels& models);

}  // namespace basin::eval

// basin/eval/baselines.hpp — what the experiment compares the full method with: the
// random-grasp baseline and the model ablations (paper claims ii and iii).
//
// The random-grasp baseline replaces inference: a wrist pose facing the object within reach
// (the palm's normal, palm +x, pointing at the cloud's centre from a random direction of the
// upper half-space, 8–12 cm away, random roll about that normal), approached from 10 cm
// further out, the hand closing during the last half of the approach.
#pragma once

#include "basin/cloud/mesh.hpp"
#include "basin/core/rng.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/learn/grasp_model.hpp"
#include "basin/sim/trial.hpp"

namespace basin::eval {

/// The random-grasp baseline's plan for a cloud (see the header comment). Throws
/// std::invalid_argument for an empty cloud.
formats::Grasp random_grasp(const hand::HandModel& hand, const cloud::PointCloud& cloud, Rng& rng);

/// Model ablations: keep only the first trajectory of every bundle; keep only the first
/// example of every grasp type.
learn::GraspModels single_trajectory(const learn::GraspModels& models);
learn::GraspModels single_example(const learn::GraspModels& models);

}  // namespace basin::eval

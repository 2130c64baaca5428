// basin/learn/learner.hpp — demonstration set → learned models (paper Sec. IV).
//
// For every example of the set: the training object's features are computed per view of its
// shipped clouds (normals need a single viewpoint; cloud/features.hpp) and pooled, in the
// frame of the object at its rest pose; the hand is posed at the example's equilibrium
// relative to the object (world_T_object_rest · object_T_wrist, configuration h_c^e); the
// contact models of every contact link follow (contact_model.hpp). Each trajectory of the
// bundle is resampled (grasp_model.hpp). The configuration model of each type is built from
// its examples' equilibria when used (TypeModel::configuration_model).
//
// The learner reads files only: it never runs the simulator.
#pragma once

#include <string>

#include "basin/formats/demo_set.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/learn/grasp_model.hpp"

namespace basin::learn {

/// Learns from a loaded set whose clouds live in `demo_dir`. Throws basin::FileError for a
/// missing or bad cloud, std::invalid_argument when the set does not match the hand (joint
/// names), names an unknown link, or has an empty grasp type.
GraspModels learn_models(const formats::DemoSet& demos, const std::string& demo_dir, const hand::HandModel& hand,
                         const LearnOptions& options = {});

/// The same from demo_dir/demos.json.
GraspModels learn_models(const std::string& demo_dir, const hand::HandModel& hand, const LearnOptions& options = {});

}  // namespace basin::learn

// tests/infer/synthetic_models.hpp — grasp models without a simulator run, for the infer
// tests and benchmarks (header only).
//
// synthetic_models(): the teacher's nine nominal targets (sim::teacher_targets: rim and
// pinch on the colander, handle on the saucepan) with the hand closed in free space
// (hand::free_space_closing at σ = 0.55 + 0.05·index), contact models learned from the
// training objects' sensed clouds exactly as the learner does (learn::learn_contact_models),
// and per example `trajectories` straight reaches along the teacher's approach direction
// (7–9 cm, the configuration ramping from open to the equilibrium, the motor closing in the
// last 30 %). These are not demonstrations (nothing was simulated: fingers may pass through
// the object), only models of the right shape and size.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "basin/cloud/features.hpp"
#include "basin/core/rng.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/hand/synergy.hpp"
#include "basin/learn/grasp_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/teacher.hpp"

namespace basin::infer::testing {

inline learn::GraspModels synthetic_models(const hand::HandModel& hand, int trajectories = 3, int waypoints = 20,
                                           int views = 2, double voxel = 0.003) {
  learn::GraspModels models;
  models.hand = hand.name();
  models.generator = "synthetic (tests/infer)";
  for (int k = 0; k < hand.num_dofs(); ++k) models.joint_names.push_back(hand.dof_name(k));
  for (const hand::Link& l : hand.links()) models.link_names.push_back(l.name);
  std::map<std::string, std::vector<density::Feature>> features_of;
  hand::HandData data(hand);
  Rng rng(7);
  const Eigen::VectorXd open = hand::free_space_closing(hand, 0.0);
  for (const sim::TeacherTarget& target : sim::teacher_targets()) {
    if (!features_of.count(target.object)) {
      const objects::Object object = objects::make_object(target.object);
      std::vector<density::Feature> all;
      for (int v = 0; v < views; ++v) {
        const cloud::PointCloud view = sim::training_cloud_view(object, v, views, voxel, rng);
        const std::vector<density::Feature> f = cloud::compute_features(view, {});
        all.insert(all.end(), f.begin(), f.end());
      }
      features_of[target.object] = all;
    }
    learn::TypeModel* type = nullptr;
    for (learn::TypeModel& t : models.types)
      if (t.name == target.type) type = &t;
    if (!type) {
      models.types.push_back({});
      type = &models.types.back();
      type->name = target.type;
    }
    learn::ExampleModel ex;
    ex.index = target.index;
    ex.object = target.object;
    ex.object_T_wrist = target.world_T_wrist;  // catalogue objects rest at the identity
    ex.configuration = hand::free_space_closing(hand, 0.55 + 0.05 * target.index);
    ex.motor = 1.0;
    hand::forward_kinematics(hand, data, target.world_T_wrist, ex.configuration);
    ex.contact_models = learn::learn_contact_models(hand, data, features_of[target.object], {});
    const Eigen::Vector3d wrist_approach = target.world_T_wrist.rotation.conjugate() * target.approach_direction;
    for (int j = 0; j < trajectories; ++j) {
      const double distance = 0.07 + 0.01 * j;
      std::vector<double> t;
      std::vector<Pose> final_T_wrist;
      std::vector<Eigen::VectorXd> q;
      std::vector<double> motor;
      const Eigen::VectorXd q_end = hand.clamp(ex.configuration + 0.02 * (j - 1) * Eigen::VectorXd::Ones(hand.num_dofs()));
      for (int k = 0; k < waypoints; ++k) {
        const double f = double(k) / (waypoints - 1);
        t.push_back(1.0 * f);
        final_T_wrist.push_back(Pose(wrist_approach * distance * (1 - f), Eigen::Quaterniond::Identity()));
        const double s = f < 0.7 ? 0.0 : (f - 0.7) / 0.3;
        q.push_back(open + s * (q_end - open));
        motor.push_back(0.5 * s);
      }
      ex.trajectories.push_back(learn::resample_trajectory(t, final_T_wrist, q, motor, waypoints));
    }
    type->examples.push_back(std::move(ex));
  }
  return models;
}

}  // namespace basin::infer::testing

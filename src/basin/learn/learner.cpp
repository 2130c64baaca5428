#include "basin/learn/learner.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "basin/cloud/features.hpp"
#include "basin/cloud/mesh.hpp"
#include "basin/hand/kinematics.hpp"

namespace basin::learn {

namespace {

std::vector<density::Feature> object_features(const formats::DemoCloud& cloud, const std::string& demo_dir,
                                              const LearnOptions& options) {
  cloud::FeatureOptions fo;
  fo.radius = options.feature_radius;
  fo.voxel = options.feature_voxel;
  std::vector<density::Feature> all;
  for (const std::string& file : cloud.files) {
    const cloud::PointCloud view = cloud::load_cloud(demo_dir + "/" + file);
    const std::vector<density::Feature> f = cloud::compute_features(view, fo);
    all.insert(all.end(), f.begin(), f.end());
  }
  return all;
}

}  // namespace

GraspModels learn_models(const formats::DemoSet& demos, const std::string& demo_dir, const hand::HandModel& hand,
                         const LearnOptions& options) {
  options.validate();
  // The set must be for this hand: the same coordinates in the same order.
  if (static_cast<int>(demos.joint_names.size()) != hand.num_dofs())
    throw std::invalid_argument("demonstrations have " + std::to_string(demos.joint_names.size()) +
                                " joints, the hand '" + hand.name() + "' " + std::to_string(hand.num_dofs()));
  for (int k = 0; k < hand.num_dofs(); ++k)
    if (demos.joint_names[static_cast<std::size_t>(k)] != hand.joint(hand.dof_joint(k)).name)
      throw std::invalid_argument("demonstration joint " + std::to_string(k) + " is '" + demos.joint_names[static_cast<std::size_t>(k)] +
                                  "', the hand's is '" + hand.joint(hand.dof_joint(k)).name + "'");
  if (demos.examples.empty()) throw std::invalid_argument("the demonstration set has no examples");

  GraspModels out;
  out.hand = hand.name();
  out.joint_names = demos.joint_names;
  for (const hand::Link& l : hand.links()) out.link_names.push_back(l.name);
  out.options = options;

  std::map<std::string, std::vector<density::Feature>> features_of;  // per training object
  hand::HandData data(hand);
  std::vector<std::string> type_order;
  for (const formats::DemoExample& ex : demos.examples)
    if (std::find(type_order.begin(), type_order.end(), ex.type) == type_order.end()) type_order.push_back(ex.type);

  for (const std::string& type : type_order) {
    TypeModel tm;
    tm.name = type;
    tm.configuration_sigma = options.configuration.sigma;
    for (const formats::DemoExample* ex : demos.of_type(type)) {
      if (!features_of.count(ex->object)) {
        const formats::DemoCloud* c = demos.cloud_of(ex->object);
        if (!c) throw std::invalid_argument("no cloud of training object '" + ex->object + "' in the demonstration set");
        features_of[ex->object] = object_features(*c, demo_dir, options);
      }
      ExampleModel em;
      em.index = ex->index;
      em.object = ex->object;
      em.object_T_wrist = ex->object_T_wrist;
      em.configuration = hand.clamp(ex->configuration);
      em.motor = ex->motor;
      // The hand at the equilibrium, in the frame of the clouds (object at rest).
      hand::forward_kinematics(hand, data, ex->world_T_object_rest * ex->object_T_wrist, em.configuration);
      em.contact_models = learn_contact_models(hand, data, features_of[ex->object], options.contact);
      for (const formats::DemoTrajectory& tr : ex->bundle)
        em.trajectories.push_back(resample_trajectory(tr.t, tr.final_T_wrist, tr.configuration, tr.motor, options.waypoints));
      if (em.trajectories.empty())
        throw std::invalid_argument("example " + std::to_string(ex->index) + " of type '" + type + "' has no trajectories");
      tm.examples.push_back(std::move(em));
    }
    out.types.push_back(std::move(tm));
  }
  return out;
}

GraspModels learn_models(const std::string& demo_dir, const hand::HandModel& hand, const LearnOptions& options) {
  return learn_models(formats::load_demo_set(demo_dir + "/demos.json"), demo_dir, hand, options);
}

}  // namespace basin::learn

// tests/infer/tip_models.hpp — small grasp models for the tiny test hand (tests/support):
// straight reaches, types whose one example holds the tip 2 cm above flat features facing
// down (configuration 0.3), and a flat cloud to infer on. Header only; shared by the
// pipeline and search tests.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "basin/cloud/mesh.hpp"
#include "basin/core/pose.hpp"
#include "basin/core/rng.hpp"
#include "basin/density/kde.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/learn/grasp_model.hpp"

namespace basin::infer::testing {

/// The tip pointing down: half a turn about x.
inline const Eigen::Quaterniond kDown(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));

/// n waypoints over 1 s: the wrist 5 cm below its final pose rising to it, the one joint
/// ramping from 0 to q_end, the motor from 0 to 1.
inline learn::ReachTrajectory straight_reach(int n, double q_end) {
  learn::ReachTrajectory tr;
  tr.duration = 1.0;
  for (int k = 0; k < n; ++k) {
    const double f = double(k) / (n - 1);
    tr.final_T_wrist.push_back(Pose(Eigen::Vector3d(0, 0, -0.05 * (1 - f)), Eigen::Quaterniond::Identity()));
    tr.configuration.push_back(Eigen::VectorXd::Constant(1, q_end * f));
    tr.motor.push_back(f);
  }
  return tr;
}

/// One type per name, each with one example whose contact model holds the tip 2 cm above a
/// flat feature (40 kernels, r ~ N(0, I)), facing down; configuration 0.3; two reaches.
inline learn::GraspModels tiny_models(const hand::HandModel& hand, const std::vector<std::string>& names = {"tip"}) {
  learn::GraspModels m;
  m.hand = hand.name();
  m.joint_names = {"tip_joint"};
  for (const hand::Link& l : hand.links()) m.link_names.push_back(l.name);
  for (const std::string& name : names) {
    learn::TypeModel type;
    type.name = name;
    type.configuration_sigma = 0.1;
    learn::ExampleModel ex;
    ex.index = 0;
    ex.configuration = Eigen::VectorXd::Constant(1, 0.3);
    std::vector<density::Feature> k;
    Rng rng(1);
    for (int j = 0; j < 40; ++j) {
      density::Feature f;
      f.pose = Pose(Eigen::Vector3d(0, 0, 0.02) + 0.001 * rng.normal_vector<3>(), kDown);
      f.r = Eigen::Vector2d(rng.normal(), rng.normal());
      k.push_back(f);
    }
    density::Bandwidth bw;
    bw.descriptor = 3.0;
    const std::vector<double> raw(40, 1.0);
    ex.contact_models.push_back(
        learn::ContactModel{hand.link_index("tip"), "tip", 40, raw, density::FeatureDensity(k, raw, bw)});
    ex.trajectories = {straight_reach(10, 0.3), straight_reach(10, 0.35)};
    type.examples.push_back(ex);
    m.types.push_back(type);
  }
  return m;
}

/// A flat patch 10 × 10 cm at height z0, 2 mm grid, seen from above.
inline cloud::PointCloud flat_cloud(double z0) {
  cloud::PointCloud c;
  for (int i = -25; i <= 25; ++i)
    for (int j = -25; j <= 25; ++j) c.points.push_back(Eigen::Vector3d(0.002 * i, 0.002 * j, z0));
  c.viewpoint = Eigen::Vector3d(0, 0, 1);
  return c;
}

}  // namespace basin::infer::testing

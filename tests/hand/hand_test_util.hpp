// Shared helpers of the hand tests: the shipped model, random poses and configurations.
#pragma once

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "basin/core/pose.hpp"
#include "basin/core/rng.hpp"
#include "basin/hand/hand_model.hpp"

namespace basin::hand::test {

inline const HandModel& softhand() {
  static const HandModel model =
      HandModel::load(std::string(BASIN_DATA_DIR) + "/hands/softhand.urdf",
                      std::string(BASIN_DATA_DIR) + "/hands/softhand.synergy.json");
  return model;
}

inline Eigen::VectorXd random_configuration(const HandModel& model, Rng& rng) {
  Eigen::VectorXd q(model.num_dofs());
  for (int k = 0; k < model.num_dofs(); ++k)
    q[k] = rng.uniform(model.lower_limits()[k], model.upper_limits()[k]);
  return q;
}

inline Eigen::Quaterniond random_rotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized();
}

inline Pose random_pose(Rng& rng, double spread = 0.5) {
  return Pose(Eigen::Vector3d(rng.uniform(-spread, spread), rng.uniform(-spread, spread),
                              rng.uniform(-spread, spread)),
              random_rotation(rng));
}

/// Angle between two rotations (radians), sign-insensitive; accurate near 0 (atan2, not acos).
inline double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond r = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(r.vec().norm(), std::abs(r.w()));
}

}  // namespace basin::hand::test

// Shared fixtures of the simulator tests.
#pragma once

#include <cmath>

#include <Eigen/Geometry>

#include "basin/core/pose.hpp"
#include "basin/formats/grasp_plan.hpp"

namespace basin::sim::test {

/// A power grasp of the catalogue saucepan's handle (found by hand and checked in
/// simulation): the handle, which leaves the wall at (0.1235, 0, 0.08) and rises at 12°
/// along +x, lies across the fingers at hand point (0.025, 0, 0.20), `s` metres along it;
/// the palm faces down onto it. The wrist comes down from 8 cm above in 1 s with the motor
/// at `sigma_end` at the end (0 until 0.7 s).
inline formats::Grasp saucepan_handle_grasp(double s = 0.08, double sigma_end = 0.5) {
  const double rise = 12.0 * 3.14159265358979323846 / 180.0;
  const Eigen::Vector3d u(std::cos(rise), 0, std::sin(rise)), n(-std::sin(rise), 0, std::cos(rise));
  const Eigen::Vector3d centre = Eigen::Vector3d(0.0885 + 0.035, 0, 0.08) + s * u;
  Eigen::Matrix3d r;
  r.col(0) = -n;
  r.col(1) = u;
  r.col(2) = r.col(0).cross(r.col(1));
  Pose world_T_wrist(Eigen::Vector3d::Zero(), Eigen::Quaterniond(r));
  world_T_wrist.position = centre - r * Eigen::Vector3d(0.025, 0, 0.20);
  Pose start = world_T_wrist;
  start.position += 0.08 * n;
  formats::Grasp g;
  g.type = "handle";
  g.object = "saucepan";
  g.wrist_trajectory = {{0.0, start}, {1.0, world_T_wrist}};
  g.motor = {{0.0, 0.0}, {0.7, 0.0}, {1.0, sigma_end}};
  return g;
}

}  // namespace basin::sim::test

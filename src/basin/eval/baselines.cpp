#include "basin/eval/baselines.hpp"

#include <cmath>
#include <stdexcept>

#include "basin/hand/kinematics.hpp"

namespace basin::eval {

formats::Grasp random_grasp(const hand::HandModel& hand, const cloud::PointCloud& cloud, Rng& rng) {
  if (cloud.points.empty()) throw std::invalid_argument("random grasp: empty cloud");
  Eigen::Vector3d lo = cloud.points[0], hi = cloud.points[0];
  for (const Eigen::Vector3d& p : cloud.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  Eigen::Vector3d d;  // from the object towards the hand: a direction of the upper half-space
  do {
    d = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  } while (d.norm() < 1e-9 || d.z() / d.norm() < 0.2);
  d.normalize();
  // Palm +x (the palm's normal, towards which the fingers curl) points at the object: −d.
  const Eigen::Vector3d x = -d;
  Eigen::Vector3d helper = std::abs(x.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  Eigen::Vector3d y = helper.cross(x).normalized();
  const double roll = rng.uniform(-M_PI, M_PI);
  y = Eigen::AngleAxisd(roll, x) * y;
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = x.cross(y);
  const Eigen::Quaterniond q(r);
  const Pose wrist_T_palm =
      hand.palm_link() >= 0 ? hand::wrist_T_link(hand, hand.palm_link(), Eigen::VectorXd::Zero(hand.num_dofs())) : Pose();
  const double distance = rng.uniform(0.08, 0.12);
  auto wrist_for_palm_at = [&](const Eigen::Vector3d& palm_position) {
    const Pose world_T_palm(palm_position, q);
    return world_T_palm * wrist_T_palm.inverse();
  };
  formats::Grasp g;
  g.type = "random";
  g.wrist_trajectory.push_back({0.0, wrist_for_palm_at(centre + (distance + 0.10) * d)});
  g.wrist_trajectory.push_back({1.5, wrist_for_palm_at(centre + distance * d)});
  g.motor.push_back({0.0, 0.0});
  g.motor.push_back({0.75, 0.0});
  g.motor.push_back({1.5, 0.5});
  return g;
}

learn::GraspModels single_trajectory(const learn::GraspModels& models) {
  learn::GraspModels m = models;
  for (learn::TypeModel& t : m.types)
    for (learn::ExampleModel& e : t.examples)
      if (e.trajectories.size() > 1) e.trajectories.resize(1);
  return m;
}

learn::GraspModels single_example(const learn::GraspModels& models) {
  learn::GraspModels m = models;
  for (learn::TypeModel& t : m.types)
    if (t.examples.size() > 1) t.examples.erase(t.examples.begin() + 1, t.examples.end());
  return m;
}

}  // namespace basin::eval

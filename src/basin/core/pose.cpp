#include "basin/core/pose.hpp"

#include <algorithm>
#include <cmath>

namespace basin {

Eigen::Vector3d quaternion_log(const Eigen::Quaterniond& q_in) {
  Eigen::Quaterniond q = q_in.normalized();
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // shorter rotation, angle ≤ π
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // θ ≈ 2 s
  const double theta = 2.0 * std::atan2(s, q.w());
  return (theta / s) * v;
}

Eigen::Matrix<double, 6, 1> pose_log_about(const Pose& reference, const Pose& pose) {
  const Pose delta = reference.inverse() * pose;
  Eigen::Matrix<double, 6, 1> xi;
  xi.head<3>() = delta.position;
  xi.tail<3>() = quaternion_log(delta.rotation);
  return xi;
}

double rotation_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // 2 atan2(|vec|, |w|) of the relative rotation: well conditioned near 0 and π, where
  // 2 acos(|a·b|) loses half the digits.
  const Eigen::Quaterniond d = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

}  // namespace basin

// basin/core/pose.hpp — rigid poses in 3D: a position and a unit quaternion.
//
// Conventions
//   * A pose named `a_T_b` maps coordinates of frame b into frame a:
//       p_a = a_T_b * p_b,   a_T_c = a_T_b * b_T_c,   b_T_a = a_T_b.inverse().
//     Compositions read right when the inner frame names meet (…_T_b * b_T_…).
//   * Quaternions are Eigen's: stored x, y, z, w; constructed Quaternion(w, x, y, z).
//     A pose's quaternion is kept unit; q and −q are the same rotation.
//   * Lengths are metres, angles radians.
//
// The paper writes poses as v = (p, q) and composition as ∘ (Eq. 11, 15); here that is
// operator*. The inverse is v⁻¹ = (−q⁻¹ p, q⁻¹) (Eq. 15's text).
//
// PoseT is templated on the scalar so that the same code runs with double and with
// ceres::Jet for automatic differentiation; `Pose` is PoseT<double>.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace basin {

template <typename Scalar>
struct PoseT {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Quaternion = Eigen::Quaternion<Scalar>;

  Vector3 position = Vector3::Zero();
  Quaternion rotation = Quaternion::Identity();

  PoseT() = default;
  PoseT(const Vector3& p, const Quaternion& q) : position(p), rotation(q) {}

  static PoseT identity() { return PoseT(); }

  /// From an isometry (its linear part must be a rotation).
  static PoseT from_isometry(const Eigen::Transform<Scalar, 3, Eigen::Isometry>& t) {
    return PoseT(t.translation(), Quaternion(t.linear()).normalized());
  }
  Eigen::Transform<Scalar, 3, Eigen::Isometry> to_isometry() const {
    Eigen::Transform<Scalar, 3, Eigen::Isometry> t = Eigen::Transform<Scalar, 3, Eigen::Isometry>::Identity();
    t.linear() = rotation.toRotationMatrix();
    t.translation() = position;
    return t;
  }

  /// a_T_b * b_T_c = a_T_c.
  PoseT operator*(const PoseT& b_T_c) const {
    return PoseT(position + rotation * b_T_c.position, rotation * b_T_c.rotation);
  }
  /// a_T_b * p_b = p_a.
  Vector3 operator*(const Vector3& p_b) const { return position + rotation * p_b; }

  /// a_T_b.inverse() = b_T_a = (−q⁻¹ p, q⁻¹).
  PoseT inverse() const {
    const Quaternion q_inv = rotation.conjugate();
    return PoseT(-(q_inv * position), q_inv);
  }

  /// Renormalises the quaternion (after accumulation of rounding).
  PoseT normalized() const { return PoseT(position, rotation.normalized()); }

  template <typename Other>
  PoseT<Other> cast() const {
    return PoseT<Other>(position.template cast<Other>(), rotation.template cast<Other>());
  }
};

using Pose = PoseT<double>;

/// Rotation vector (axis × angle, |ω| ≤ π) → unit quaternion; exact near zero.
template <typename Scalar>
Eigen::Quaternion<Scalar> quaternion_exp(const Eigen::Matrix<Scalar, 3, 1>& omega) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Scalar theta_sq = omega.squaredNorm();
  Scalar real, k;
  if (theta_sq < Scalar(1e-16)) {  // Taylor: cos ≈ 1 − θ²/8, sin(θ/2)/θ ≈ 1/2 − θ²/48
    real = Scalar(1) - theta_sq / Scalar(8);
    k = Scalar(0.5) - theta_sq / Scalar(48);
  } else {
    const Scalar theta = sqrt(theta_sq);
    real = cos(theta / Scalar(2));
    k = sin(theta / Scalar(2)) / theta;
  }
  return Eigen::Quaternion<Scalar>(real, k * omega.x(), k * omega.y(), k * omega.z());
}

/// Unit quaternion → rotation vector with |ω| ≤ π (the shorter of q, −q).
Eigen::Vector3d quaternion_log(const Eigen::Quaterniond& q);

/// Pose from tangent coordinates ξ = (translation, rotation vector) about `reference`:
/// reference * (t, exp(ω)). The 6 wrist coordinates the optimisers see.
template <typename Scalar>
PoseT<Scalar> pose_exp_about(const PoseT<Scalar>& reference, const Eigen::Matrix<Scalar, 6, 1>& xi) {
  const Eigen::Matrix<Scalar, 3, 1> t = xi.template head<3>();
  const Eigen::Matrix<Scalar, 3, 1> w = xi.template tail<3>();
  return reference * PoseT<Scalar>(t, quaternion_exp<Scalar>(w));
}

/// Inverse of pose_exp_about: ξ such that pose_exp_about(reference, ξ) == pose.
Eigen::Matrix<double, 6, 1> pose_log_about(const Pose& reference, const Pose& pose);

/// Angle in radians between two rotations, in [0, π].
double rotation_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace basin

#include <gtest/gtest.h>

#include "basin/core/pose.hpp"
#include "basin/core/rng.hpp"

namespace basin {
namespace {

Pose random_pose(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return Pose(Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()), q.normalized());
}

void expect_pose_near(const Pose& a, const Pose& b, double tol) {
  EXPECT_LT((a.position - b.position).norm(), tol);
  EXPECT_LT(rotation_angle(a.rotation, b.rotation), tol);
}

TEST(Pose, ComposeWithInverseIsIdentity) {
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const Pose a_T_b = random_pose(rng);
    expect_pose_near(a_T_b * a_T_b.inverse(), Pose::identity(), 1e-12);
    expect_pose_near(a_T_b.inverse() * a_T_b, Pose::identity(), 1e-12);
  }
}

TEST(Pose, CompositionIsAssociativeAndMatchesIsometry) {
  Rng rng(2);
  for (int i = 0; i < 100; ++i) {
    const Pose a = random_pose(rng), b = random_pose(rng), c = random_pose(rng);
    expect_pose_near((a * b) * c, a * (b * c), 1e-12);
    const Eigen::Isometry3d iso = a.to_isometry() * b.to_isometry();
    expect_pose_near(Pose::from_isometry(iso), a * b, 1e-12);
    const Eigen::Vector3d p(rng.normal(), rng.normal(), rng.normal());
    EXPECT_LT(((a * b) * p - iso * p).norm(), 1e-12);
    EXPECT_LT((a * (b * p) - (a * b) * p).norm(), 1e-12);
  }
}

TEST(Pose, InverseActsAsInverseOnPoints) {
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    const Pose a_T_b = random_pose(rng);
    const Eigen::Vector3d p_b(rng.normal(), rng.normal(), rng.normal());
    EXPECT_LT((a_T_b.inverse() * (a_T_b * p_b) - p_b).norm(), 1e-12);
  }
}

// Eq. 15: u = v⁻¹ ∘ s, so v ∘ u = s.
TEST(Pose, RelativePoseOfEq15RoundTrips) {
  Rng rng(4);
  for (int i = 0; i < 100; ++i) {
    const Pose world_T_feature = random_pose(rng);
    const Pose world_T_link = random_pose(rng);
    const Pose feature_T_link = world_T_feature.inverse() * world_T_link;
    expect_pose_near(world_T_feature * feature_T_link, world_T_link, 1e-12);
  }
}

TEST(Pose, TangentCoordinatesRoundTrip) {
  Rng rng(5);
  for (int i = 0; i < 100; ++i) {
    const Pose ref = random_pose(rng);
    Eigen::Matrix<double, 6, 1> xi;
    for (int k = 0; k < 6; ++k) xi[k] = 0.5 * rng.normal();
    if (xi.tail<3>().norm() > 3.0) continue;  // keep |ω| < π
    const Pose p = pose_exp_about(ref, xi);
    EXPECT_LT((pose_log_about(ref, p) - xi).norm(), 1e-10);
  }
  // Exact near zero.
  Eigen::Matrix<double, 6, 1> tiny = Eigen::Matrix<double, 6, 1>::Constant(1e-10);
  EXPECT_LT((pose_log_about(Pose(), pose_exp_about(Pose(), tiny)) - tiny).norm(), 1e-18);
}

TEST(Pose, QuaternionExpMatchesAngleAxis) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
  for (double angle : {1e-9, 0.1, 1.0, 3.0}) {
    const Eigen::Quaterniond a = quaternion_exp<double>(angle * axis);
    const Eigen::Quaterniond b(Eigen::AngleAxisd(angle, axis));
    EXPECT_LT(rotation_angle(a, b), 1e-12) << angle;
    EXPECT_NEAR(rotation_angle(a, Eigen::Quaterniond::Identity()), angle, 1e-9);
  }
}

}  // namespace
}  // namespace basin

// Surface features against analytic surfaces: principal curvatures (values and sign),
// principal directions, normals, frames, voxel query points, invariance to rigid motion.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>

#include <Eigen/Geometry>

#include "basin/cloud/features.hpp"
#include "basin/cloud/sensor.hpp"
#include "basin/core/rng.hpp"
#include "shapes.hpp"

namespace basin::cloud {
namespace {

using test::graph_cloud;
using test::median;

constexpr double kNoise = 0.0005;  // 0.5 mm depth noise
constexpr double kStep = 0.002;    // 2 mm sampling, about a depth camera's at 0.65 m

/// The cap z = √(r² − x² − y²) (the outside of a sphere seen from above).
PointCloud sphere_cap(double r, std::uint64_t seed) {
  return graph_cloud([r](double x, double y) { return std::sqrt(r * r - x * x - y * y); },
                     [r](double x, double y) { return x * x + y * y <= 0.81 * r * r; }, r, kStep, kNoise, seed);
}

/// The inside of a bowl z = R − √(R² − x² − y²) seen from above.
PointCloud bowl(double r, std::uint64_t seed) {
  return graph_cloud([r](double x, double y) { return r - std::sqrt(r * r - x * x - y * y); },
                     [r](double x, double y) { return x * x + y * y <= 0.64 * r * r; }, r, kStep, kNoise, seed);
}

/// A cylinder of radius r along y, seen from above.
PointCloud cylinder(double r, std::uint64_t seed) {
  return graph_cloud([r](double x, double) { return std::sqrt(r * r - x * x); },
                     [r](double x, double y) { return std::abs(x) <= 0.9 * r && std::abs(y) <= 0.05; }, 0.05, kStep,
                     kNoise, seed);
}

struct Errors {
  double k1 = 0, k2 = 0;
};

Errors median_errors(const std::vector<SurfacePoint>& points, double k1, double k2) {
  std::vector<double> e1, e2;
  for (const SurfacePoint& p : points) {
    e1.push_back(std::abs(p.k1 - k1));
    e2.push_back(std::abs(p.k2 - k2));
  }
  return {median(e1), median(e2)};
}

TEST(Features, SphereCurvatureIsOneOverRadiusAndConvex) {
  const double r = 0.03, k = 1.0 / r;  // 33.3 /m
  const std::vector<SurfacePoint> points = compute_surface_points(sphere_cap(r, 1));
  ASSERT_GT(points.size(), 400u);
  const Errors e = median_errors(points, k, k);
  EXPECT_LT(e.k1, 0.10 * k);
  EXPECT_LT(e.k2, 0.10 * k);
  std::size_t convex = 0;
  for (const SurfacePoint& p : points) convex += p.k1 > 0 && p.k2 > 0;
  EXPECT_GT(convex, 0.95 * points.size());
}

TEST(Features, CylinderCurvatureAndDirections) {
  const double r = 0.04, k = 1.0 / r;  // (25, 0) /m
  const std::vector<SurfacePoint> points = compute_surface_points(cylinder(r, 2));
  ASSERT_GT(points.size(), 1000u);
  const Errors e = median_errors(points, k, 0.0);
  EXPECT_LT(e.k1, 0.10 * k);
  EXPECT_LT(e.k2, 0.10 * k);
  // k2 (no bending) runs along the axis y; k1 around it.
  std::vector<double> axis_angle, ring_angle;
  for (const SurfacePoint& p : points) {
    axis_angle.push_back(std::acos(std::min(1.0, std::abs(p.k2_direction.y()))));
    ring_angle.push_back(std::asin(std::min(1.0, std::abs(p.k1_direction.y()))));
  }
  EXPECT_LT(median(axis_angle), 5.0 * test::kPi / 180);
  EXPECT_LT(median(ring_angle), 5.0 * test::kPi / 180);
}

TEST(Features, PlaneHasZeroCurvatureAndTheNoiseAsResidual) {
  const PointCloud plane = graph_cloud([](double, double) { return 0.0; },
                                       [](double x, double y) { return std::abs(x) <= 0.04 && std::abs(y) <= 0.04; },
                                       0.04, kStep, kNoise, 3);
  const std::vector<SurfacePoint> points = compute_surface_points(plane);
  ASSERT_GT(points.size(), 1000u);
  const Errors e = median_errors(points, 0.0, 0.0);
  EXPECT_LT(e.k1, 2.0);
  EXPECT_LT(e.k2, 2.0);
  std::vector<double> rms, tilt;
  for (const SurfacePoint& p : points) {
    rms.push_back(p.fit_rms);
    tilt.push_back(std::acos(std::min(1.0, p.normal.z())));
  }
  EXPECT_NEAR(median(rms), kNoise, 0.1 * kNoise);  // the residual is the depth noise
  EXPECT_LT(median(tilt), 0.02);
}

TEST(Features, SaddleAtTheOriginHasOppositeCurvatures) {
  const double R = 0.05;  // z = (x² − y²)/(2R): k = ±1/R = ±20 /m at the origin
  const PointCloud saddle = graph_cloud([R](double x, double y) { return (x * x - y * y) / (2 * R); },
                                        [](double x, double y) { return std::abs(x) <= 0.04 && std::abs(y) <= 0.04; },
                                        0.04, kStep, kNoise, 4);
  std::vector<SurfacePoint> near_origin;
  for (const SurfacePoint& p : compute_surface_points(saddle))
    if (p.position.head<2>().norm() <= 0.005) near_origin.push_back(p);
  ASSERT_GE(near_origin.size(), 15u);
  const Errors e = median_errors(near_origin, 1.0 / R, -1.0 / R);
  EXPECT_LT(e.k1, 0.10 / R);
  EXPECT_LT(e.k2, 0.10 / R);
  // With the normal up (+z), the surface bends away from it along y: k1's direction is y.
  std::vector<double> angle;
  for (const SurfacePoint& p : near_origin) angle.push_back(std::acos(std::min(1.0, std::abs(p.k1_direction.y()))));
  EXPECT_LT(median(angle), 10.0 * test::kPi / 180);
}

TEST(Features, InsideOfABowlIsConcaveWithTheOppositeSignOfTheSphere) {
  const double R = 0.05;
  const std::vector<SurfacePoint> inside = compute_surface_points(bowl(R, 5));
  const std::vector<SurfacePoint> outside = compute_surface_points(sphere_cap(R, 6));
  ASSERT_GT(inside.size(), 400u);
  ASSERT_GT(outside.size(), 400u);
  const Errors concave = median_errors(inside, -1.0 / R, -1.0 / R);
  const Errors convex = median_errors(outside, 1.0 / R, 1.0 / R);
  EXPECT_LT(concave.k1, 0.10 / R);
  EXPECT_LT(concave.k2, 0.10 / R);
  EXPECT_LT(convex.k1, 0.10 / R);
  EXPECT_LT(convex.k2, 0.10 / R);
  for (const SurfacePoint& p : inside) EXPECT_GT(p.normal.z(), 0.0);  // towards the camera above
}

TEST(Features, SensedSphereMeshGivesItsCurvature) {
  const double r = 0.03;
  CameraParams camera;  // default table-top view, 0.5 mm noise
  Rng rng(17);
  const SensedCloud sensed = sense(test::sphere_mesh(r), camera, rng);
  const std::vector<SurfacePoint> points = compute_surface_points(sensed.cloud);
  ASSERT_GT(points.size(), 300u);
  const Errors e = median_errors(points, 1.0 / r, 1.0 / r);
  EXPECT_LT(e.k1, 0.10 / r);
  EXPECT_LT(e.k2, 0.10 / r);
  for (const SurfacePoint& p : points) {
    EXPECT_GT(p.normal.dot(sensed.cloud.viewpoint - p.position), 0.0);
    EXPECT_GT(p.normal.dot(p.position.normalized()), 0.9);  // outward, nearly radial
  }
}

TEST(Features, FramesAreRightHandedWithCanonicalSignAndHalfTurnFlipsThem) {
  const std::vector<SurfacePoint> points = compute_surface_points(cylinder(0.04, 7));
  ASSERT_FALSE(points.empty());
  for (const SurfacePoint& p : points) {
    EXPECT_GE(p.k1, p.k2);
    Eigen::Index k = 0;
    p.k1_direction.cwiseAbs().maxCoeff(&k);
    EXPECT_GT(p.k1_direction[k], 0.0);
    const density::Feature f = p.feature();
    const Eigen::Matrix3d frame = f.pose.rotation.toRotationMatrix();
    EXPECT_LT((frame.col(0) - p.k1_direction).norm(), 1e-9);
    EXPECT_LT((frame.col(1) - p.k2_direction).norm(), 1e-9);
    EXPECT_LT((frame.col(2) - p.normal).norm(), 1e-9);
    EXPECT_NEAR(frame.determinant(), 1.0, 1e-9);
    EXPECT_EQ(f.pose.position, p.position);
    EXPECT_EQ(f.r, Eigen::Vector2d(p.k1, p.k2));
    const Eigen::Matrix3d turned = half_turn(f).pose.rotation.toRotationMatrix();
    EXPECT_LT((turned.col(0) + p.k1_direction).norm(), 1e-9);
    EXPECT_LT((turned.col(1) + p.k2_direction).norm(), 1e-9);
    EXPECT_LT((turned.col(2) - p.normal).norm(), 1e-9);
  }
}

TEST(Features, InvariantUnderRigidMotion) {
  const PointCloud cloud = sphere_cap(0.03, 8);
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d t(0.3, -0.1, 0.8);
  PointCloud moved = cloud;
  for (Eigen::Vector3d& p : moved.points) p = q * p + t;
  moved.viewpoint = q * cloud.viewpoint + t;
  const std::vector<SurfacePoint> a = compute_surface_points(cloud), b = compute_surface_points(moved);
  ASSERT_EQ(a.size(), b.size());
  std::vector<double> dk, dn;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].index, b[i].index);
    dk.push_back(std::abs(a[i].k1 - b[i].k1) + std::abs(a[i].k2 - b[i].k2));
    dn.push_back((q * a[i].normal - b[i].normal).norm());
  }
  EXPECT_LT(median(dk), 1e-6);
  EXPECT_LT(median(dn), 1e-9);
}

TEST(Features, VoxelQueriesOnePointPerVoxelWithFullCloudNeighbourhoods) {
  const PointCloud cloud = cylinder(0.04, 9);
  const double voxel = 0.006;
  const std::vector<std::size_t> chosen = voxel_query_points(cloud.points, voxel);
  std::set<std::tuple<long, long, long>> all_voxels, chosen_voxels;
  const auto key = [&](const Eigen::Vector3d& p) {
    return std::make_tuple(static_cast<long>(std::floor(p.x() / voxel)), static_cast<long>(std::floor(p.y() / voxel)),
                           static_cast<long>(std::floor(p.z() / voxel)));
  };
  for (const Eigen::Vector3d& p : cloud.points) all_voxels.insert(key(p));
  for (const std::size_t i : chosen) chosen_voxels.insert(key(cloud.points[i]));
  EXPECT_EQ(chosen.size(), all_voxels.size());
  EXPECT_EQ(chosen_voxels.size(), all_voxels.size());

  FeatureOptions options;
  const std::vector<SurfacePoint> every = compute_surface_points(cloud, options);
  options.voxel = voxel;
  const std::vector<SurfacePoint> sparse = compute_surface_points(cloud, options);
  EXPECT_LT(sparse.size(), every.size() / 4);
  EXPECT_GT(sparse.size(), chosen.size() * 9 / 10);
  for (const SurfacePoint& s : sparse) {
    const auto same = std::find_if(every.begin(), every.end(), [&](const SurfacePoint& p) { return p.index == s.index; });
    ASSERT_NE(same, every.end());
    EXPECT_EQ(same->k1, s.k1);
    EXPECT_EQ(same->k2, s.k2);
    EXPECT_EQ(same->normal, s.normal);
  }
}

TEST(Features, SparsePointsGetNoFeatureAndOptionsAreValidated) {
  PointCloud sparse;
  for (int i = 0; i < 20; ++i) sparse.points.emplace_back(0.05 * i, 0.0, 0.0);
  EXPECT_TRUE(compute_features(sparse).empty());
  FeatureOptions bad;
  bad.radius = 0.0;
  EXPECT_THROW(compute_features(sphere_cap(0.03, 1), bad), std::invalid_argument);
  bad = FeatureOptions{};
  bad.min_neighbours = 5;
  EXPECT_THROW(compute_features(sphere_cap(0.03, 1), bad), std::invalid_argument);
  bad = FeatureOptions{};
  bad.voxel = -1;
  EXPECT_THROW(compute_features(sphere_cap(0.03, 1), bad), std::invalid_argument);
  PointCloud nan_cloud = sphere_cap(0.03, 1);
  nan_cloud.points[5].x() = std::nan("");
  EXPECT_THROW(compute_features(nan_cloud), std::invalid_argument);
}

TEST(Features, DeterministicOrderAndValues) {
  const PointCloud cloud = sphere_cap(0.03, 10);
  const std::vector<density::Feature> a = compute_features(cloud), b = compute_features(cloud);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pose.position, b[i].pose.position);
    EXPECT_EQ(a[i].pose.rotation.coeffs(), b[i].pose.rotation.coeffs());
    EXPECT_EQ(a[i].r, b[i].r);
  }
}

TEST(Features, VoxelSizeForCountHitsTheTarget) {
  const PointCloud cloud = cylinder(0.04, 11);  // ~2 000 points
  for (const std::size_t target : {200u, 500u, 1000u}) {
    const double voxel = voxel_size_for_count(cloud.points, target);
    const double count = static_cast<double>(voxel_query_points(cloud.points, voxel).size());
    EXPECT_NEAR(count, static_cast<double>(target), 0.1 * target) << target;
  }
  EXPECT_EQ(voxel_size_for_count(cloud.points, cloud.points.size()), 0.0);
  EXPECT_THROW(voxel_size_for_count(cloud.points, 0), std::invalid_argument);
}

}  // namespace
}  // namespace basin::cloud

// The virtual depth camera against analytic shapes: points on the surface, noise,
// determinism, analytic visible fractions, and ray casts against brute force.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include <Eigen/Geometry>

#include "basin/cloud/features.hpp"
#include "basin/cloud/sensor.hpp"
#include "basin/core/rng.hpp"
#include "shapes.hpp"

namespace basin::cloud {
namespace {

using test::box_mesh;
using test::sphere_mesh;

/// Distance from p to the surface of the box |x_i| ≤ h_i (centred at the origin).
double box_surface_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& h) {
  const Eigen::Vector3d q = p.cwiseAbs() - h;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return std::abs(outside + inside);
}

/// Möller–Trumbore over every triangle: the brute-force oracle for the ODE ray caster.
double brute_force_ray(const TriangleMesh& mesh, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = -1.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]], e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
    const Eigen::Vector3d pv = d.cross(e2);
    const double det = e1.dot(pv);
    if (std::abs(det) < 1e-15) continue;
    const Eigen::Vector3d tv = o - a;
    const double u = tv.dot(pv) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d qv = tv.cross(e1);
    const double v = d.dot(qv) / det;
    if (v < 0 || u + v > 1) continue;
    const double s = e2.dot(qv) / det;
    if (s >= 0 && (best < 0 || s < best)) best = s;
  }
  return best;
}

TEST(Sensor, CameraGeometryAndValidation) {
  CameraParams camera;
  camera.target = Eigen::Vector3d(0.1, 0.2, 0.05);
  const Eigen::Vector3d offset = camera.position() - camera.target;
  EXPECT_NEAR(offset.norm(), camera.distance_m, 1e-12);
  EXPECT_NEAR(std::asin(offset.z() / offset.norm()) * 180 / test::kPi, camera.elevation_deg, 1e-9);
  EXPECT_NEAR(std::atan2(offset.y(), offset.x()) * 180 / test::kPi, camera.azimuth_deg, 1e-9);
  EXPECT_NO_THROW(camera.validate());
  const auto bad = [](auto change) {
    CameraParams c;
    change(c);
    EXPECT_THROW(c.validate(), std::invalid_argument);
  };
  bad([](CameraParams& c) { c.width = 0; });
  bad([](CameraParams& c) { c.height = -3; });
  bad([](CameraParams& c) { c.fov_y_deg = 180; });
  bad([](CameraParams& c) { c.elevation_deg = 91; });
  bad([](CameraParams& c) { c.distance_m = 0; });
  bad([](CameraParams& c) { c.noise_m = -1e-3; });
  bad([](CameraParams& c) { c.max_range_m = std::nan(""); });
  bad([](CameraParams& c) { c.target.x() = std::numeric_limits<double>::infinity(); });
  Rng rng(1);
  EXPECT_THROW(sense(TriangleMesh{}, CameraParams{}, rng), std::invalid_argument);
}

TEST(Sensor, RayCastsMatchBruteForce) {
  const TriangleMesh mesh = sphere_mesh(0.05, 12, 24, Eigen::Vector3d(0.01, 0.0, 0.02));
  Rng rng(11);
  int hits = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d origin(rng.normal(0, 0.3), rng.normal(0, 0.3), rng.normal(0, 0.3));
    const Eigen::Vector3d aim(rng.normal(0, 0.04), rng.normal(0, 0.04), rng.normal(0, 0.04));
    const Eigen::Vector3d d = (aim - origin).normalized();
    const double expected = brute_force_ray(mesh, origin, d);
    const double got = cast_ray(mesh, origin, d, 10.0);
    if (expected < 0) {
      EXPECT_LT(got, 0.0) << i;
    } else {
      ++hits;
      EXPECT_NEAR(got, expected, 1e-6) << i;
    }
  }
  EXPECT_GT(hits, 100);
}

TEST(Sensor, NoiseFreePointsLieOnTheBoxAndTheViewpointIsTheCamera) {
  const Eigen::Vector3d h(0.04, 0.05, 0.06);
  CameraParams camera;
  camera.noise_m = 0.0;
  Rng rng(3);
  const SensedCloud sensed = sense(box_mesh(h), camera, rng);
  ASSERT_GT(sensed.cloud.points.size(), 1000u);
  EXPECT_EQ(sensed.cloud.viewpoint, camera.position());
  EXPECT_TRUE(sensed.cloud.normals.empty());
  double worst = 0.0;
  for (const Eigen::Vector3d& p : sensed.cloud.points) worst = std::max(worst, box_surface_distance(p, h));
  EXPECT_LT(worst, 2e-6);
  // The camera sees the +x, +y and +z faces (azimuth 30°, elevation 40°): 3 of 6 faces,
  // exactly half the area of each pair.
  const double total = 8 * (h.x() * h.y() + h.x() * h.z() + h.y() * h.z());
  const double seen = 4 * (h.y() * h.z() + h.x() * h.z() + h.x() * h.y());
  EXPECT_NEAR(sensed.coverage, seen / total, 1e-9);
  // Every point is on a seen face: one coordinate at +h.
  for (const Eigen::Vector3d& p : sensed.cloud.points)
    EXPECT_LT((p - h).cwiseAbs().minCoeff(), 2e-6) << p.transpose();
}

TEST(Sensor, NoisyPointsLieOnTheSphereWithinNoise) {
  const double r = 0.05, noise = 0.0005;
  CameraParams camera;
  camera.noise_m = noise;
  Rng rng(5);
  const SensedCloud sensed = sense(sphere_mesh(r), camera, rng);
  ASSERT_GT(sensed.cloud.points.size(), 500u);
  double sum_sq = 0.0, worst = 0.0;
  for (const Eigen::Vector3d& p : sensed.cloud.points) {
    const double e = p.norm() - r;
    sum_sq += e * e;
    worst = std::max(worst, std::abs(e));
  }
  const double rms = std::sqrt(sum_sq / sensed.cloud.points.size());
  // The depth error ε along the ray moves the point by ε/cos(off-axis angle) along the ray;
  // its radial part is smaller by the incidence cosine, so rms ≤ σ and |e| < 6σ (+ facets).
  EXPECT_LT(rms, 1.05 * noise);
  EXPECT_GT(rms, 0.3 * noise);
  EXPECT_LT(worst, 6 * noise);
}

TEST(Sensor, SameSeedSameCloudDifferentSeedDifferentNoise) {
  const TriangleMesh mesh = sphere_mesh(0.04, 32, 64);
  CameraParams camera;
  Rng a(42), b(42), c(43);
  const SensedCloud first = sense(mesh, camera, a), second = sense(mesh, camera, b), third = sense(mesh, camera, c);
  ASSERT_EQ(first.cloud.points.size(), second.cloud.points.size());
  for (std::size_t i = 0; i < first.cloud.points.size(); ++i) ASSERT_EQ(first.cloud.points[i], second.cloud.points[i]);
  EXPECT_EQ(first.coverage, second.coverage);
  ASSERT_EQ(first.cloud.points.size(), third.cloud.points.size());  // same pixels hit
  EXPECT_EQ(first.coverage, third.coverage);                       // coverage needs no rng
  std::size_t different = 0;
  for (std::size_t i = 0; i < first.cloud.points.size(); ++i) different += first.cloud.points[i] != third.cloud.points[i];
  EXPECT_EQ(different, first.cloud.points.size());
}

TEST(Sensor, SphereCoverageIsTheAnalyticCap) {
  // From distance D a sphere of radius r shows the cap cut by the tangent cone, of area
  // fraction (1 − r/D)/2 < 1/2.
  const double r = 0.05;
  for (const double distance : {0.2, 0.65}) {
    CameraParams camera;
    camera.distance_m = distance;
    camera.fov_y_deg = 60;
    const double expected = 0.5 * (1.0 - r / distance);
    EXPECT_NEAR(visible_area_fraction(sphere_mesh(r), camera), expected, 0.005) << distance;
  }
}

TEST(Sensor, CoverageCountsOcclusionAndTheFieldOfView) {
  const double s = 0.05, t = 0.01;
  TriangleMesh scene = box_mesh(Eigen::Vector3d::Constant(s));
  scene.append(box_mesh(Eigen::Vector3d::Constant(t), Eigen::Vector3d(-0.2, 0, 0)));  // hidden behind
  CameraParams camera;
  camera.azimuth_deg = 0;
  camera.elevation_deg = 0;
  // Only the big box's +x face is seen.
  const double expected = (4 * s * s) / (6 * 4 * s * s + 6 * 4 * t * t);
  EXPECT_NEAR(visible_area_fraction(scene, camera), expected, 1e-9);
  // Looking from (0, 0.65, 0), both boxes show their +y face, and the small box at x = −0.2
  // its +x face too (the big box's ±x faces are edge-on).
  camera.azimuth_deg = 90;
  EXPECT_NEAR(visible_area_fraction(scene, camera), (4 * s * s + 8 * t * t) / (6 * 4 * s * s + 6 * 4 * t * t), 1e-9);
  // Aimed away from the scene, nothing is seen and no point returned.
  camera.target = Eigen::Vector3d(0, 3, 0);
  Rng rng(1);
  const SensedCloud away = sense(scene, camera, rng);
  EXPECT_EQ(away.coverage, 0.0);
  EXPECT_TRUE(away.cloud.points.empty());
  // Beyond the maximum range nothing is seen either.
  camera = CameraParams{};
  camera.max_range_m = 0.3;
  EXPECT_EQ(visible_area_fraction(scene, camera), 0.0);
}

TEST(Sensor, NormalsOfASensedCloudFaceTheCameraAndMatchTheSphere) {
  const double r = 0.05;
  CameraParams camera;
  Rng rng(9);
  const SensedCloud sensed = sense(sphere_mesh(r), camera, rng);
  const PointCloud with = with_normals(sensed.cloud);
  ASSERT_EQ(with.normals.size(), with.points.size());
  std::vector<double> angles;
  for (std::size_t i = 0; i < with.points.size(); ++i) {
    EXPECT_GT(with.normals[i].dot(with.viewpoint - with.points[i]), 0.0) << i;
    angles.push_back(std::acos(std::clamp(with.normals[i].dot(with.points[i].normalized()), -1.0, 1.0)));
  }
  EXPECT_LT(test::median(angles), 0.05);  // about 3°
  for (const SurfacePoint& p : compute_surface_points(sensed.cloud))
    EXPECT_GT(p.normal.dot(sensed.cloud.viewpoint - p.position), 0.0) << p.index;
}

TEST(Sensor, FaceOnSquareHitsExactlyThePixelsThePinholeModelPredicts) {
  // Camera on +x (azimuth 0, elevation 0) at distance D from the origin, a cube of half-size
  // s: pixel (i, j) sees the face x = s iff its ray crosses |y|, |z| ≤ s there. Counting
  // those pixels analytically checks the pinhole model and the bounding-box culling.
  const double s = 0.05, distance = 0.4;
  CameraParams camera;
  camera.azimuth_deg = 0;
  camera.elevation_deg = 0;
  camera.distance_m = distance;
  camera.noise_m = 0;
  camera.width = 160;
  camera.height = 120;
  Rng rng(1);
  const SensedCloud sensed = sense(box_mesh(Eigen::Vector3d::Constant(s)), camera, rng);
  const double focal = 0.5 * camera.height / std::tan(0.5 * camera.fov_y_deg * test::kPi / 180);
  std::vector<Eigen::Vector3d> expected;
  for (int j = 0; j < camera.height; ++j)
    for (int i = 0; i < camera.width; ++i) {
      // right = (0, 1, 0), up = (0, 0, 1), forward = (−1, 0, 0); the plane x = s is at depth D − s.
      const double y = (i + 0.5 - 0.5 * camera.width) / focal * (distance - s);
      const double z = -(j + 0.5 - 0.5 * camera.height) / focal * (distance - s);
      if (std::abs(y) <= s && std::abs(z) <= s) expected.emplace_back(s, y, z);
    }
  ASSERT_EQ(sensed.cloud.points.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_LT((sensed.cloud.points[k] - expected[k]).norm(), 1e-6) << k;
}

TEST(Sensor, ConcurrentCallsGiveTheSequentialResults) {
  const TriangleMesh mesh = sphere_mesh(0.05, 24, 48);
  const CameraParams camera;
  std::vector<SensedCloud> sequential, parallel(4);
  for (int k = 0; k < 4; ++k) {
    Rng rng(100 + k);
    sequential.push_back(sense(mesh, camera, rng));
  }
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      Rng rng(100 + k);
      parallel[k] = sense(mesh, camera, rng);
    });
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < 4; ++k) {
    ASSERT_EQ(parallel[k].cloud.points.size(), sequential[k].cloud.points.size());
    EXPECT_EQ(parallel[k].coverage, sequential[k].coverage);
    for (std::size_t i = 0; i < parallel[k].cloud.points.size(); ++i)
      ASSERT_EQ(parallel[k].cloud.points[i], sequential[k].cloud.points[i]);
  }
}

}  // namespace
}  // namespace basin::cloud

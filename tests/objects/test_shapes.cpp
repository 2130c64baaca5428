// Oracles: brute force over densely sampled shape surfaces (written here from each shape's
// parametric definition) for signed distances and bounds; the Hausdorff bound between a
// tangent polygonal frustum and the round one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <vector>

#include "basin/core/rng.hpp"
#include "basin/objects/shape.hpp"

namespace basin::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Oracle {
  std::vector<Eigen::Vector3d> surface;                    // shape frame
  std::function<bool(const Eigen::Vector3d&)> inside;      // shape frame
  double spacing;                                          // max gap between samples
};

// Surface samples of a box, capsule, cylinder or sphere in its own frame.
Oracle oracle_for(const Shape& s) {
  Oracle o;
  const int n = 60;
  if (s.kind == Shape::Kind::Box) {
    const Eigen::Vector3d h = 0.5 * s.size;
    for (int a = 0; a < 3; ++a)
      for (int sign : {-1, 1})
        for (int i = 0; i <= n; ++i)
          for (int j = 0; j <= n; ++j) {
            Eigen::Vector3d p;
            p[a] = sign * h[a];
            p[(a + 1) % 3] = -h[(a + 1) % 3] + 2 * h[(a + 1) % 3] * i / n;
            p[(a + 2) % 3] = -h[(a + 2) % 3] + 2 * h[(a + 2) % 3] * j / n;
            o.surface.push_back(p);
          }
    o.inside = [h](const Eigen::Vector3d& p) { return (p.cwiseAbs() - h).maxCoeff() < 0; };
    o.spacing = 2 * h.maxCoeff() / n;
  } else if (s.kind == Shape::Kind::Sphere || s.kind == Shape::Kind::Capsule) {
    const double r = s.size.x(), hl = s.kind == Shape::Kind::Capsule ? 0.5 * s.size.y() : 0.0;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j < 2 * n; ++j) {
        const double th = kPi * i / n, ph = kPi * j / n;
        Eigen::Vector3d p(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th));
        p.z() += p.z() >= 0 ? hl : -hl;
        o.surface.push_back(p);
      }
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j < 2 * n; ++j) {
        const double ph = kPi * j / n;
        o.surface.emplace_back(r * std::cos(ph), r * std::sin(ph), -hl + 2 * hl * i / n);
      }
    o.inside = [r, hl](const Eigen::Vector3d& p) {
      const Eigen::Vector3d c(0, 0, std::clamp(p.z(), -hl, hl));
      return (p - c).norm() < r;
    };
    o.spacing = std::max(kPi * r / n, 2 * hl / n);
  } else if (s.kind == Shape::Kind::Cylinder) {
    const double r = s.size.x(), hl = 0.5 * s.size.y();
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j < 2 * n; ++j) {
        const double ph = kPi * j / n;
        o.surface.emplace_back(r * std::cos(ph), r * std::sin(ph), -hl + 2 * hl * i / n);
        for (double z : {-hl, hl})
          o.surface.emplace_back(r * i / n * std::cos(ph), r * i / n * std::sin(ph), z);
      }
    o.inside = [r, hl](const Eigen::Vector3d& p) { return p.head<2>().norm() < r && std::abs(p.z()) < hl; };
    o.spacing = std::max(kPi * r / n, 2 * hl / n);
  }
  return o;
}

void expect_distance_matches_brute_force(const Shape& s, std::uint64_t seed) {
  const Oracle o = oracle_for(s);
  Rng rng(seed);
  Eigen::Vector3d lo, hi;
  shape_bounds(s, lo, hi);
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.03);
  for (int q = 0; q < 200; ++q) {
    Eigen::Vector3d p_object;
    for (int i = 0; i < 3; ++i) p_object[i] = rng.uniform(lo[i] - pad[i], hi[i] + pad[i]);
    const Eigen::Vector3d p = s.object_T_shape.inverse() * p_object;
    double best = 1e9;
    for (const auto& x : o.surface) best = std::min(best, (x - p).norm());
    const double expected = o.inside(p) ? -best : best;
    EXPECT_NEAR(signed_distance(s, p_object), expected, o.spacing) << kind_name(s.kind) << " query " << q;
  }
  // Bounds contain every surface sample and are attained (to the sampling).
  Eigen::Vector3d slo = Eigen::Vector3d::Constant(1e9), shi = -slo;
  for (const auto& x : o.surface) {
    const Eigen::Vector3d w = s.object_T_shape * x;
    slo = slo.cwiseMin(w);
    shi = shi.cwiseMax(w);
  }
  EXPECT_LE((lo - slo).maxCoeff(), 1e-12);
  EXPECT_GE((hi - shi).minCoeff(), -1e-12);
  EXPECT_LT((slo - lo).maxCoeff(), o.spacing);
  EXPECT_LT((hi - shi).maxCoeff(), o.spacing);
}

const Pose kTilted(Eigen::Vector3d(0.1, -0.05, 0.2),
                   Eigen::Quaterniond(Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized())));

TEST(Shapes, BoxDistanceMatchesBruteForce) {
  expect_distance_matches_brute_force(make_box(kTilted, Eigen::Vector3d(0.08, 0.03, 0.05)), 1);
}

TEST(Shapes, CapsuleDistanceMatchesBruteForce) {
  const Shape s = make_capsule(Eigen::Vector3d(0.01, 0.02, 0.0), Eigen::Vector3d(0.07, -0.01, 0.05), 0.012);
  EXPECT_NEAR(s.size.y(), std::sqrt(0.06 * 0.06 + 0.03 * 0.03 + 0.05 * 0.05), 1e-15);
  EXPECT_NEAR((s.object_T_shape.rotation * Eigen::Vector3d::UnitZ()).dot(Eigen::Vector3d(0.06, -0.03, 0.05).normalized()), 1.0, 1e-12);
  expect_distance_matches_brute_force(s, 2);
}

TEST(Shapes, CylinderDistanceMatchesBruteForce) {
  expect_distance_matches_brute_force(make_cylinder(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.02, 0.03, 0.04), 0.03), 3);
}

TEST(Shapes, SphereDistanceMatchesBruteForce) {
  expect_distance_matches_brute_force(make_sphere(Eigen::Vector3d(0.3, 0.1, -0.2), 0.04), 4);
}

TEST(Shapes, FrustumIsClosedConvexAndWithinItsHausdorffBoundOfTheRoundOne) {
  const double r0 = 0.05, r1 = 0.02, z0 = 0.01, z1 = 0.09;
  const int sides = 64;
  const Shape s = make_frustum(r0, z0, r1, z1, sides);
  ASSERT_EQ(s.kind, Shape::Kind::Convex);
  // Closed and outward: every directed edge once, its reverse once; faces face away
  // from the centroid.
  std::map<std::pair<int, int>, int> edges;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : s.convex_points) centroid += p;
  centroid /= static_cast<double>(s.convex_points.size());
  for (const auto& f : s.convex_faces) {
    for (int i = 0; i < 3; ++i) ++edges[{f[i], f[(i + 1) % 3]}];
    const Eigen::Vector3d& a = s.convex_points[f[0]];
    const Eigen::Vector3d n = (s.convex_points[f[1]] - a).cross(s.convex_points[f[2]] - a);
    EXPECT_GT(n.dot(a - centroid), 0.0);
  }
  for (const auto& [e, c] : edges) {
    EXPECT_EQ(c, 1);
    EXPECT_EQ(edges.count({e.second, e.first}), 1u);
  }
  // Round frustum sampled densely (lateral surface and both discs).
  std::vector<Eigen::Vector3d> round;
  const int n = 120;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double ph = kPi * j / n, f = static_cast<double>(i) / n;
      const double r = r0 + (r1 - r0) * f;
      round.emplace_back(r * std::cos(ph), r * std::sin(ph), z0 + (z1 - z0) * f);
      round.emplace_back(r0 * f * std::cos(ph), r0 * f * std::sin(ph), z0);
      round.emplace_back(r1 * f * std::cos(ph), r1 * f * std::sin(ph), z1);
    }
  auto inside_round = [&](const Eigen::Vector3d& p) {
    if (p.z() <= z0 || p.z() >= z1) return false;
    return p.head<2>().norm() < r0 + (r1 - r0) * (p.z() - z0) / (z1 - z0);
  };
  const double hausdorff = r0 * (1.0 / std::cos(kPi / sides) - 1.0);  // tangent faces' corners stick out
  const double spacing = (z1 - z0) / n + kPi * r0 / n;
  Rng rng(5);
  for (int q = 0; q < 300; ++q) {
    const Eigen::Vector3d p(rng.uniform(-0.08, 0.08), rng.uniform(-0.08, 0.08), rng.uniform(-0.02, 0.12));
    double best = 1e9;
    for (const auto& x : round) best = std::min(best, (x - p).norm());
    const double expected = inside_round(p) ? -best : best;
    EXPECT_NEAR(signed_distance(s, p), expected, hausdorff + spacing) << q;
  }
  // The polygonal frustum contains the round one: every round sample is inside or on it.
  for (std::size_t i = 0; i < round.size(); i += 7) EXPECT_LE(signed_distance(s, round[i]), 1e-12);
  // A cone (r1 = 0) is closed too.
  const Shape cone = make_frustum(0.03, 0.0, 0.0, 0.05, 12);
  EXPECT_EQ(cone.convex_faces.size(), static_cast<std::size_t>(10 + 12));
  EXPECT_NEAR(signed_distance(cone, Eigen::Vector3d(0, 0, 0.06)), 0.01, 1e-12);  // above the apex
  EXPECT_THROW(make_frustum(0.0, 0.0, 0.0, 0.1, 8), std::invalid_argument);
  EXPECT_THROW(make_frustum(0.1, 0.1, 0.1, 0.0, 8), std::invalid_argument);
}

TEST(Shapes, ShapeMeshesLieOnTheirShapes) {
  const std::vector<Shape> shapes = {make_box(kTilted, Eigen::Vector3d(0.08, 0.03, 0.05)),
                                     make_capsule(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.05, 0, 0.05), 0.01),
                                     make_cylinder(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.0, 0.05, 0.0), 0.02),
                                     make_sphere(Eigen::Vector3d(0, 0, 0.1), 0.03), make_frustum(0.04, 0.0, 0.02, 0.05, 16)};
  for (const Shape& s : shapes) {
    const cloud::TriangleMesh m = shape_mesh(s);
    ASSERT_FALSE(m.triangles.empty());
    for (const auto& v : m.vertices) EXPECT_NEAR(signed_distance(s, v), 0.0, 1e-9) << kind_name(s.kind);
  }
}

TEST(Shapes, WallShapesOfAPotAreADiscAndARingOfBoxes) {
  const double t = 0.003, r = 0.08, h = 0.1;
  const Profile mid = {{0, t / 2}, {r, t / 2}, {r, h}};
  const std::vector<Shape> s = wall_shapes(mid, t, 0.025);
  ASSERT_GE(s.size(), 2u);
  EXPECT_EQ(s[0].kind, Shape::Kind::Cylinder);
  EXPECT_NEAR(s[0].size.x(), r + t / 2, 1e-12);  // reaches the outer corner
  EXPECT_NEAR(s[0].size.y(), t, 1e-12);
  const int boxes = static_cast<int>(s.size()) - 1;
  EXPECT_EQ(boxes, static_cast<int>(std::lround(2 * kPi * (r + t / 2) / 0.025)));
  for (int i = 1; i <= boxes; ++i) {
    EXPECT_EQ(s[i].kind, Shape::Kind::Box);
    EXPECT_NEAR(s[i].size.z(), t, 1e-12);
    EXPECT_NEAR(s[i].object_T_shape.position.head<2>().norm(), r, 1e-12);  // centred on the mid-surface
    // The wall's outer surface at the seam between two boxes is covered by them.
    const double seam = 2 * kPi * i / boxes;
    const Eigen::Vector3d outer((r + 0.499 * t) * std::cos(seam), (r + 0.499 * t) * std::sin(seam), 0.05);
    double d = 1e9;
    for (const Shape& x : s) d = std::min(d, signed_distance(x, outer));
    EXPECT_LE(d, 0.0) << i;
  }
  EXPECT_THROW(wall_shapes({{0, 0}, {0.05, 0.01}, {0.05, 0.1}}, t), std::invalid_argument);  // sloping base from the axis
}

// The ring's outer surface, as a function of azimuth, is a polygon: at a box's centre it is
// the wall's outer radius R, at its corner (each box 1.02 times as wide as its sector's
// chord, so corners overlap) R sqrt(1 + (1.02 tan(pi/n))^2). Measured by bisection along
// horizontal rays on the union's signed distance; wall_max_boxes scales the clamp with the
// width.
TEST(Shapes, WallRingsOuterRadiusSpreadsAsThePolygonsCorners) {
  const double t = 0.003, r = 0.1, h = 0.1, R = r + t / 2;
  const Profile mid = {{0, t / 2}, {r, t / 2}, {r, h}};
  double previous = 1e9;
  for (double w : {0.03, 0.015, 0.0075}) {
    const std::vector<Shape> s = wall_shapes(mid, t, w, 12, wall_max_boxes(w));
    const int n = static_cast<int>(s.size()) - 1;
    ASSERT_EQ(n, static_cast<int>(std::lround(2 * kPi * R / w))) << w;
    auto outer = [&](double phi) {  // largest radius at mid-height where the union is solid
      double lo = r, hi = r + 0.02;
      for (int k = 0; k < 60; ++k) {
        const double m = 0.5 * (lo + hi);
        double d = 1e9;
        for (const Shape& x : s) d = std::min(d, signed_distance(x, Eigen::Vector3d(m * std::cos(phi), m * std::sin(phi), 0.05)));
        (d <= 0 ? lo : hi) = m;
      }
      return lo;
    };
    const double tn = 1.02 * std::tan(kPi / n), corner = R * std::sqrt(1 + tn * tn);
    for (int i = 0; i < n; i += 5) {  // box i is centred at azimuth 2 pi (i + 1/2) / n
      const double centre = 2 * kPi * (i + 0.5) / n;
      EXPECT_NEAR(outer(centre), R, 1e-9) << w << " box " << i;
      EXPECT_NEAR(outer(centre + std::atan(tn) - 1e-9), corner, 1e-8) << w << " box " << i;
    }
    double least = 1e9, most = 0;
    for (int k = 0; k < 2000; ++k) {
      const double rho = outer(2 * kPi * k / 2000.0);
      least = std::min(least, rho);
      most = std::max(most, rho);
    }
    EXPECT_GE(least, R - 1e-9) << w;      // nowhere inside the round wall
    EXPECT_LE(most, corner + 1e-9) << w;  // nowhere beyond the corners
    EXPECT_LT(corner - R, previous / 3) << w;  // half the width: about a quarter of the spread
    previous = corner - R;
  }
  EXPECT_EQ(wall_max_boxes(0.03), 32);
  EXPECT_EQ(wall_max_boxes(0.015), 64);
  EXPECT_EQ(wall_max_boxes(0.1), 12);
  EXPECT_THROW(wall_max_boxes(0.0), std::invalid_argument);
}

TEST(Shapes, TubeShapesUseCylindersAtBuriedEnds) {
  const Polyline p = {{0, 0, 0}, {0.02, 0, 0}, {0.04, 0, 0.02}, {0.04, 0, 0.05}};
  const std::vector<Shape> s = tube_shapes(p, 0.006, true, false);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].kind, Shape::Kind::Cylinder);
  EXPECT_EQ(s[1].kind, Shape::Kind::Capsule);
  EXPECT_EQ(s[2].kind, Shape::Kind::Capsule);
  // The buried end does not stick out beyond its end point along the path.
  EXPECT_NEAR(signed_distance(s[0], Eigen::Vector3d(-0.001, 0, 0)), 0.001, 1e-12);
  EXPECT_NEAR(signed_distance(s[2], Eigen::Vector3d(0.04, 0, 0.05 + 0.006)), 0.0, 1e-12);
}

}  // namespace
}  // namespace basin::objects

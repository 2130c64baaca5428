// Oracles: Pappus's theorem for solids of revolution (exact for the revolved polygon up to
// the inscribed-polygon factor (N/2π)·sin(2π/N)), closed-form volumes of spheres,
// cylinders and boxes, and an independent edge count for closedness and winding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "basin/objects/mass_properties.hpp"
#include "basin/objects/mesh_builder.hpp"

namespace basin::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Every undirected edge used exactly twice, once in each direction.
bool closed_and_consistent(const cloud::TriangleMesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles)
    for (int i = 0; i < 3; ++i) ++directed[{t[i], t[(i + 1) % 3]}];
  for (const auto& [e, n] : directed) {
    if (n != 1) return false;
    auto it = directed.find({e.second, e.first});
    if (it == directed.end() || it->second != 1) return false;
  }
  return !m.triangles.empty();
}

// Pappus: V = 2π · A · r̄ for a polygon in the (r, z) half-plane, times the factor for an
// inscribed N-gon cross-section.
double pappus_volume(const Profile& p, int segments) {
  double a = 0.0, ar = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& u = p[i];
    const Eigen::Vector2d& v = p[(i + 1) % p.size()];
    const double c = u.x() * v.y() - v.x() * u.y();
    a += 0.5 * c;
    ar += c * (u.x() + v.x()) / 6.0;
  }
  const double n = segments;
  return 2.0 * kPi * ar * (n / (2.0 * kPi)) * std::sin(2.0 * kPi / n);
}

TEST(Revolve, SolidCylinderMatchesPappusAndIsClosed) {
  const Profile p = {{0.0, 0.0}, {0.05, 0.0}, {0.05, 0.12}, {0.0, 0.12}};
  for (int n : {3, 7, 48}) {
    const cloud::TriangleMesh m = revolve(p, n);
    EXPECT_TRUE(closed_and_consistent(m)) << n;
    const double exact_polygon = 0.5 * n * std::sin(2 * kPi / n) * 0.05 * 0.05 * 0.12;
    EXPECT_NEAR(signed_volume(m), exact_polygon, 1e-15) << n;
    EXPECT_NEAR(signed_volume(m), pappus_volume(p, n), 1e-15) << n;
  }
}

TEST(Revolve, AnnulusWithoutPolesMatchesPappus) {
  const Profile p = {{0.03, 0.0}, {0.05, 0.01}, {0.045, 0.06}, {0.02, 0.04}};
  const cloud::TriangleMesh m = revolve(p, 40);
  EXPECT_TRUE(closed_and_consistent(m));
  EXPECT_NEAR(signed_volume(m) / pappus_volume(p, 40), 1.0, 1e-12);
}

TEST(Revolve, RejectsBadProfiles) {
  EXPECT_THROW(revolve({{0, 0}, {1, 0}}, 8), std::invalid_argument);
  EXPECT_THROW(revolve({{0, 0}, {0, 1}, {1, 0}}, 8), std::invalid_argument);  // clockwise
  EXPECT_THROW(revolve({{0, 0}, {1, 0}, {0, 1}}, 2), std::invalid_argument);
  EXPECT_THROW(revolve({{-0.1, 0}, {1, 0}, {0, 1}}, 8), std::invalid_argument);
  EXPECT_THROW(revolve({{0, 0}, {1, 0}, {0, NAN}}, 8), std::invalid_argument);
}

TEST(ThickProfile, HemisphericalShellVolumeIsAnalytic) {
  // Midline: a quarter circle of radius R from the pole (bottom) to the equator; the
  // wall's solid is then close to the shell between radii R ± t/2 (below the equator),
  // (2/3)π((R+t/2)³ − (R−t/2)³), plus the rounded rim's half torus.
  const double r = 0.1, t = 0.004;
  Profile mid;
  const int steps = 90;
  for (int i = 0; i <= steps; ++i) {
    const double a = -0.5 * kPi + 0.5 * kPi * i / steps;
    mid.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  mid.front().x() = 0.0;
  const ShellProfile shell = thick_profile(mid, t, 8);
  EXPECT_FALSE(shell.closed_vessel);
  const int n = 256;
  const cloud::TriangleMesh m = revolve(shell.polygon, n);
  EXPECT_TRUE(closed_and_consistent(m));
  EXPECT_NEAR(signed_volume(m) / pappus_volume(shell.polygon, n), 1.0, 1e-12);
  const double shell_volume = 2.0 / 3.0 * kPi * (std::pow(r + t / 2, 3) - std::pow(r - t / 2, 3));
  const double rim = 0.5 * kPi * (t / 2) * (t / 2) * 2 * kPi * r;  // half a torus of tube radius t/2
  EXPECT_NEAR(signed_volume(m) / (shell_volume + rim), 1.0, 2e-3);
}

TEST(ThickProfile, ClosedVesselIsOuterMinusInnerCylinder) {
  const double t = 0.002, r = 0.04, h = 0.1;
  const Profile mid = {{0, t / 2}, {r - t / 2, t / 2}, {r - t / 2, h - t / 2}, {0, h - t / 2}};
  const ShellProfile shell = thick_profile(mid, t);
  EXPECT_TRUE(shell.closed_vessel);
  const int n = 64;
  const cloud::TriangleMesh m = revolve(shell.polygon, n);
  EXPECT_TRUE(closed_and_consistent(m));
  const double k = 0.5 * n * std::sin(2 * kPi / n);  // N-gon area / r²
  const double expected = k * (r * r * h - (r - t) * (r - t) * (h - 2 * t));
  EXPECT_NEAR(signed_volume(m), expected, 1e-12);
  const Eigen::Vector3d lo = m.min_corner(), hi = m.max_corner();
  EXPECT_NEAR(lo.z(), 0.0, 1e-15);
  EXPECT_NEAR(hi.z(), h, 1e-15);
  EXPECT_NEAR(hi.x(), r, 1e-15);
}

TEST(ThickProfile, RejectsBadMidlines) {
  EXPECT_THROW(thick_profile({{0.01, 0}, {0.05, 0}}, 0.002), std::invalid_argument);  // not on the axis
  EXPECT_THROW(thick_profile({{0, 0}, {0.05, 0}}, 0.0), std::invalid_argument);
  EXPECT_THROW(thick_profile({{0, 0}, {0.05, 0}, {0.0, 0.001}}, 0.002), std::invalid_argument);  // hairpin
  EXPECT_THROW(thick_profile({{0, 0}, {0, 0}, {0.05, 0.01}}, 0.002), std::invalid_argument);
}

TEST(Revolve, HolesKeepTheMeshClosedAndRemoveTheirCells) {
  const double t = 0.003;
  const Profile mid = {{0, t / 2}, {0.04, t / 2}, {0.06, t / 2}, {0.06, 0.05}, {0.06, 0.08}};
  const ShellProfile shell = thick_profile(mid, t, 2);
  const int n = 32;
  const cloud::TriangleMesh full = revolve(shell.polygon, n);
  std::vector<RevolveHole> holes;
  for (int j = 0; j < n; j += 2) holes.push_back({shell.outer_edge(1), shell.inner_edge(1), j});  // base slots
  for (int j = 1; j < n; j += 4) holes.push_back({shell.outer_edge(3), shell.inner_edge(3), j});  // wall windows
  const cloud::TriangleMesh perforated = revolve(shell.polygon, n, holes);
  EXPECT_TRUE(closed_and_consistent(perforated));
  // Each hole removes one cell: the quad (outer a, outer b, inner b, inner a) of the wall's
  // profile swept over one angular step with chord cross-sections, whose volume is
  // sin(Δφ) ∫ r dA over the quad (each z-slice is a fan of triangles ½ r² sin Δφ).
  auto cell_volume = [&](int k) {
    const Profile quad = {shell.polygon[shell.outer_vertex[k]], shell.polygon[shell.outer_vertex[k + 1]],
                          shell.polygon[shell.inner_vertex[k + 1]], shell.polygon[shell.inner_vertex[k]]};
    double moment = 0.0;  // ∫ r dA by the shoelace formula
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d& u = quad[i];
      const Eigen::Vector2d& v = quad[(i + 1) % 4];
      moment += (u.x() * v.y() - v.x() * u.y()) * (u.x() + v.x()) / 6.0;
    }
    return std::sin(2 * kPi / n) * moment;
  };
  const double expected = 16 * cell_volume(1) + 8 * cell_volume(3);
  EXPECT_GT(cell_volume(1), 0.0);
  EXPECT_NEAR(signed_volume(full) - signed_volume(perforated), expected, 1e-14);
  // A base cell is about (0.02 m × r Δφ × t): the oracle is not degenerate.
  EXPECT_NEAR(cell_volume(1) / (0.021 * 0.05 * 2 * kPi / n * t), 1.0, 0.1);
  EXPECT_THROW(revolve(shell.polygon, n, {{shell.outer_edge(1), shell.inner_edge(1), n}}), std::invalid_argument);
  EXPECT_THROW(revolve(shell.polygon, n, {{shell.outer_edge(0), shell.inner_edge(0), 0}}), std::invalid_argument);  // on the axis
  EXPECT_THROW(revolve(shell.polygon, n, {holes[0], holes[0]}), std::invalid_argument);
}

TEST(SweepTube, StraightAndMitredTubesHaveAreaTimesLength) {
  const double r = 0.01;
  const int sides = 12;
  const double polygon_area = 0.5 * sides * std::sin(2 * kPi / sides) * r * r;
  const cloud::TriangleMesh straight = sweep_tube({{0, 0, 0}, {0.1, 0.05, 0.02}}, r, sides);
  EXPECT_TRUE(closed_and_consistent(straight));
  EXPECT_NEAR(signed_volume(straight), polygon_area * std::sqrt(0.01 + 0.0025 + 0.0004), 1e-15);
  // A mitred polyline: the wedges gained and lost at each mitre cancel, so the volume is
  // the cross-section times the centreline length.
  const Polyline bent = {{0, 0, 0}, {0.1, 0, 0}, {0.15, 0.06, 0}, {0.15, 0.1, 0.05}};
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < bent.size(); ++i) length += (bent[i + 1] - bent[i]).norm();
  const cloud::TriangleMesh m = sweep_tube(bent, r, sides);
  EXPECT_TRUE(closed_and_consistent(m));
  EXPECT_NEAR(signed_volume(m) / (polygon_area * length), 1.0, 1e-12);
}

TEST(SweepTube, RoundCapsAddAboutASphere) {
  const double r = 0.01, l = 0.08;
  const cloud::TriangleMesh m = sweep_tube({{0, 0, 0}, {0, 0, l}}, r, 32, TubeCap::Round, TubeCap::Round);
  EXPECT_TRUE(closed_and_consistent(m));
  const double capsule = kPi * r * r * l + 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(signed_volume(m) / capsule, 1.0, 0.02);
  EXPECT_LT(signed_volume(m), capsule);  // inscribed polyhedron
  EXPECT_NEAR(m.min_corner().z(), -r, 1e-12);
  EXPECT_NEAR(m.max_corner().z(), l + r, 1e-12);
}

TEST(SweepTube, RoundedPolylineKeepsEndsAndShortensCorners) {
  const Polyline p = {{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}};
  const Polyline q = rounded_polyline(p, 0.02, 6);
  EXPECT_EQ(q.front(), p.front());
  EXPECT_EQ(q.back(), p.back());
  // The arc's midpoint lies at distance r(√2 − 1) from the corner... inside the corner.
  double closest = 1e9;
  for (const auto& v : q) closest = std::min(closest, (v - p[1]).norm());
  EXPECT_NEAR(closest, 0.02 * (std::sqrt(2.0) - 1.0), 1e-12);
  EXPECT_TRUE(closed_and_consistent(sweep_tube(q, 0.005, 10)));
  EXPECT_THROW(sweep_tube({{0, 0, 0}, {0.1, 0, 0}, {0.0, 0.001, 0}}, 0.005, 10), std::invalid_argument);  // hairpin
  EXPECT_THROW(sweep_tube({{0, 0, 0}}, 0.005, 10), std::invalid_argument);
  EXPECT_THROW(sweep_tube({{0, 0, 0}, {0, 0, 1}}, -1.0, 10), std::invalid_argument);
}

TEST(BoxMesh, ClosedExactVolumeAndSubdivided) {
  const Eigen::Vector3d size(0.2, 0.08, 0.25);
  const cloud::TriangleMesh m = box_mesh(size, 0.02);
  EXPECT_TRUE(closed_and_consistent(m));
  EXPECT_NEAR(signed_volume(m), size.prod(), 1e-15);
  // 10 × 4 × 13 cells: surface vertices = all lattice points minus the interior ones.
  EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>(11 * 5 * 14 - 9 * 3 * 12));
  EXPECT_EQ(m.triangles.size(), static_cast<std::size_t>(4 * (10 * 4 + 4 * 13 + 10 * 13)));
  EXPECT_DOUBLE_EQ(m.min_corner().x(), -0.1);
  EXPECT_DOUBLE_EQ(m.max_corner().z(), 0.125);
  const cloud::TriangleMesh inverted = flipped(m);
  EXPECT_TRUE(closed_and_consistent(inverted));
  EXPECT_NEAR(signed_volume(inverted), -size.prod(), 1e-15);
  EXPECT_THROW(box_mesh(Eigen::Vector3d(0.1, 0.0, 0.1)), std::invalid_argument);
}

// Distance from q to the segment ab.
double to_segment(const Eigen::Vector2d& q, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double s = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (q - (a + s * ab)).norm();
}

TEST(Simplify, KeepsCornersEndsAndAlwaysAndEveryDroppedPointNearItsChord) {
  // An L of 41 points with a 0.4 mm zigzag: within 1.5 mm only the ends and the corner stay.
  Profile p;
  for (int i = 0; i <= 20; ++i) p.emplace_back(0.005 * i, (i % 2 ? 0.0004 : 0.0));
  for (int i = 1; i <= 20; ++i) p.emplace_back(0.1 + (i % 2 ? 0.0004 : 0.0), 0.005 * i);
  const Profile q = simplify(p, 0.0015);
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(q[0], p.front());
  EXPECT_EQ(q[1], p[20]);
  EXPECT_EQ(q[2], p.back());
  // `always` keeps its points, negative indices from the end.
  const Profile k = simplify(p, 0.0015, {5, -2});
  ASSERT_EQ(k.size(), 5u);
  EXPECT_EQ(k[1], p[5]);
  EXPECT_EQ(k[3], p[p.size() - 2]);
  // Brute force on a noisy curve: the kept points are a subsequence with both ends, and every
  // dropped point lies within the tolerance of the chord between its kept neighbours.
  Profile c;
  for (int i = 0; i <= 200; ++i) {
    const double a = 0.01 * i;
    c.emplace_back(0.05 + 0.03 * std::sin(3.0 * a) + 0.0003 * std::sin(97.0 * i), 0.2 * a);
  }
  for (double tol : {0.0005, 0.0015, 0.005}) {
    const Profile s = simplify(c, tol);
    EXPECT_EQ(s.front(), c.front());
    EXPECT_EQ(s.back(), c.back());
    std::size_t j = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (j < s.size() && c[i] == s[j]) {
        ++j;
        continue;
      }
      ASSERT_GT(j, 0u);
      ASSERT_LT(j, s.size());
      EXPECT_LE(to_segment(c[i], s[j - 1], s[j]), tol + 1e-15) << "point " << i << " at tol " << tol;
    }
    EXPECT_EQ(j, s.size()) << "the kept points are not a subsequence";
    EXPECT_LT(s.size(), c.size());
  }
  // Short polylines come back as they are; 3D polylines the same way.
  EXPECT_EQ(simplify(Profile{}, 0.001).size(), 0u);
  EXPECT_EQ(simplify(Profile{{0, 0}, {1, 0}}, 0.001).size(), 2u);
  const Polyline line = {{0, 0, 0}, {0.05, 0.0001, 0}, {0.1, 0, 0}, {0.1, 0, 0.1}};
  EXPECT_EQ(simplify(line, 0.001).size(), 3u);
}

TEST(Bezier, EndsAndTangents) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(1, 1, 0), d(0, 1, 0);
  const Polyline p = bezier(a, b, c, d, 100);
  ASSERT_EQ(p.size(), 101u);
  EXPECT_EQ(p.front(), a);
  EXPECT_EQ(p.back(), d);
  EXPECT_NEAR((p[1] - p[0]).normalized().dot(Eigen::Vector3d::UnitX()), 1.0, 1e-3);
  EXPECT_NEAR(p[50].x(), 0.75, 1e-12);  // B(½) = (a + 3b + 3c + d)/8
}

}  // namespace
}  // namespace basin::objects

// objects::proxy_from_cloud: a body of revolution guessed from one view, checked against
// analytic shapes (the points of a known cylinder wall seen from one side).
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>
#include <stdexcept>

#include <gtest/gtest.h>

#include "basin/cloud/sensor.hpp"
#include "basin/core/rng.hpp"
#include "basin/objects/mass_properties.hpp"
#include "basin/objects/proxy.hpp"
#include "basin/objects/shape.hpp"

namespace basin::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The near side of an open cylinder wall (outer skin, azimuth -75..75 deg about +x, towards a
// camera on +x) and the far inner skin seen over the rim, centred at (cx, cy), radius r,
// height z_top: what one view of a straight vessel shows. Optionally a handle: a short bar of
// points 3 cm outside the wall at azimuth 0.
cloud::PointCloud cylinder_view(double cx, double cy, double r, double z_top, double t, bool handle) {
  cloud::PointCloud c;
  for (int i = 0; i <= 60; ++i)
    for (int k = 1; k <= 40; ++k) {
      const double a = (-75.0 + 2.5 * i) * kPi / 180.0, z = z_top * k / 40.0;
      c.points.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a), z);
      if (z > 0.6 * z_top)  // the far inner skin, above the near rim's line of sight
        c.points.emplace_back(cx - (r - t) * std::cos(a), cy - (r - t) * std::sin(a), z);
    }
  if (handle)
    for (int k = 0; k < 30; ++k) c.points.emplace_back(cx + r + 0.03, cy + 0.002 * (k % 3), 0.3 * z_top + 0.002 * k);
  return c;
}

double max_radial(const Object& o) {
  double m = 0;
  for (const Eigen::Vector3d& v : o.mesh.vertices) m = std::max(m, std::hypot(v.x(), v.y()));
  return m;
}

TEST(Proxy, FitsTheAxisRadiusAndHeightOfACylinderSeenFromOneSide) {
  const double r = 0.05, h = 0.12, t = 0.004;
  const Object p = proxy_from_cloud(cylinder_view(0.1, -0.2, r, h, t, false));
  // The axis within half a wall of the true one: the near side shows the outer skin (radius
  // r), the far side over the rim the inner skin (r - t), so one circle through both sits
  // about t/2 towards the camera (+x); across the view (y) it is exact by symmetry.
  EXPECT_NEAR(p.table_T_object.position.x(), 0.1 + 0.5 * t, 0.001);
  EXPECT_NEAR(p.table_T_object.position.y(), -0.2, 1e-9);
  EXPECT_EQ(p.table_T_object.position.z(), 0.0);
  // The outer skin at the wall's radius, the top at the highest point, the bottom on the table.
  EXPECT_NEAR(max_radial(p), r, 0.002);
  EXPECT_NEAR(p.bounds_max.z(), h, 0.002);
  EXPECT_NEAR(p.bounds_min.z(), 0.0, 1e-9);
  EXPECT_FALSE(p.sealed);  // an open vessel: its inside is surface
  EXPECT_FALSE(p.shapes.empty());
  // Mass: the wall's material at areal_density / wall_thickness, i.e. about the areal
  // density times the wall's mid-surface (bottom disc + side; 8 %: the upper bands' radius
  // is the median of outer and inner skin points, a 48-gon, the rounded rim).
  const ProxyOptions o;
  EXPECT_NEAR(p.mass_kg, o.areal_density / o.wall_thickness * p.material_volume_m3, 1e-12);
  const double rm = r - 0.5 * o.wall_thickness;
  const double area = kPi * rm * rm + 2.0 * kPi * rm * (h - 0.5 * o.wall_thickness);
  EXPECT_NEAR(p.mass_kg, o.areal_density * area, 0.08 * o.areal_density * area);
  // The centre of mass on the axis, below half height (the bottom disc weighs in).
  EXPECT_NEAR(p.centre_of_mass.x(), 0.0, 1e-6);
  EXPECT_NEAR(p.centre_of_mass.y(), 0.0, 1e-6);
  EXPECT_LT(p.centre_of_mass.z(), 0.5 * h);
  EXPECT_GT(p.centre_of_mass.z(), 0.25 * h);
  // The mass follows the areal density.
  ProxyOptions light;
  light.areal_density = 0.5 * o.areal_density;
  EXPECT_NEAR(proxy_from_cloud(cylinder_view(0.1, -0.2, r, h, t, false), light).mass_kg, 0.5 * p.mass_kg, 1e-9);
}

TEST(Proxy, PointsOutsideTheWallBecomeHandleBoxes) {
  const Object plain = proxy_from_cloud(cylinder_view(0.0, 0.0, 0.05, 0.12, 0.004, false));
  const Object handled = proxy_from_cloud(cylinder_view(0.0, 0.0, 0.05, 0.12, 0.004, true));
  EXPECT_GT(handled.shapes.size(), plain.shapes.size());
  EXPECT_GT(handled.mass_kg, plain.mass_kg);
  // The boxes sit where the handle's points are: 3 cm outside the wall at +x.
  EXPECT_NEAR(max_radial(handled), 0.08, 0.01);
  EXPECT_NEAR(max_radial(plain), 0.05, 0.002);
  // The wall's fit is not pulled by the handle (its points are left out of the refits).
  EXPECT_NEAR((handled.table_T_object.position - plain.table_T_object.position).norm(), 0.0, 1e-9);
}

// The twelve dev objects the areal density was fitted on; the dev set has two more (its ends of
// mass, catalogue_deep.cpp), which it was not fitted on.
const std::vector<std::string>& prior_fit_names() {
  static const std::vector<std::string> names = {"tea_mug", "conical_mug", "tankard",     "milk_jug",
                                                 "sauce_pot", "wine_cooler", "pail",      "tumbler",
                                                 "storage_jar", "planter",   "paper_bin", "bud_vase"};
  return names;
}

TEST(Proxy, ThePriorsFitSetIsTheDevSetsFirstTwelve) {
  const std::vector<std::string> dev = catalogue_names("dev");
  ASSERT_GE(dev.size(), prior_fit_names().size());
  EXPECT_TRUE(std::equal(prior_fit_names().begin(), prior_fit_names().end(), dev.begin()));
}

// The default areal density is what the header says: the median (upper middle) of mass / half
// the mesh area (a thin wall's two skins) over the twelve dev objects it was fitted on.
TEST(Proxy, DefaultArealDensityIsTheDevObjectsMedian) {
  std::vector<double> per_object;
  for (const std::string& name : prior_fit_names()) {
    const Object o = make_object(name);
    per_object.push_back(o.mass_kg / (0.5 * o.mesh.surface_area()));
  }
  ASSERT_EQ(per_object.size(), 12u);
  std::sort(per_object.begin(), per_object.end());
  EXPECT_NEAR(ProxyOptions{}.areal_density, per_object[per_object.size() / 2], 1e-9);
  EXPECT_EQ(ProxyOptions{}.areal_density, kDevArealDensity);
}

// The same mesh, mass, inertia and centre of mass (only the collision shapes may differ).
void expect_same_body_but_its_shapes(const Object& a, const Object& b) {
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices);
  EXPECT_EQ(a.mass_kg, b.mass_kg);
  EXPECT_EQ(a.inertia, b.inertia);
  EXPECT_EQ(a.centre_of_mass, b.centre_of_mass);
}

// The body's shapes of this kind whose largest side exceeds size_min (m).
int count_shapes(const Object& b, Shape::Kind kind, double size_min) {
  int n = 0;
  for (const Shape& sh : b.shapes) n += sh.kind == kind && sh.size.maxCoeff() > size_min;
  return n;
}

TEST(Proxy, WallChordsGiveFewerShapesOnTheSameWall) {
  // A straight wall seen with 0.5 mm depth noise: its band radii scatter, so the default
  // proxy has a ring of boxes per band; within 1.5 mm chords the side is one ring. The mesh,
  // the mass and the inertia are the full midline's either way.
  cloud::PointCloud view = cylinder_view(0.1, -0.2, 0.08, 0.2, 0.004, true);
  Rng rng(5);
  for (Eigen::Vector3d& q : view.points) q += 0.0005 * Eigen::Vector3d(rng.normal(), rng.normal(), 0.0);
  const Object banded = proxy_from_cloud(view);
  ProxyOptions o;
  o.wall_chord_tolerance = 0.0015;
  const Object chords = proxy_from_cloud(view, o);
  expect_same_body_but_its_shapes(chords, banded);
  const auto count = count_shapes;
  // The handle's voxels (8 mm boxes) are the same; the wall's boxes fewer: one ring.
  const int handle_boxes = static_cast<int>(banded.shapes.size()) - count(banded, Shape::Kind::Box, 0.0085) -
                           count(banded, Shape::Kind::Cylinder, 0.0);
  EXPECT_GT(handle_boxes, 0);
  EXPECT_EQ(static_cast<int>(chords.shapes.size()) - count(chords, Shape::Kind::Box, 0.0085) -
                count(chords, Shape::Kind::Cylinder, 0.0),
            handle_boxes);
  const int ring = count(chords, Shape::Kind::Box, 0.0085);
  EXPECT_LT(ring, count(banded, Shape::Kind::Box, 0.0085) / 4);
  EXPECT_EQ(count(chords, Shape::Kind::Cylinder, 0.0), 1);  // the bottom
  // The same wall: every outer mesh vertex of the side (radius within 3 mm of the largest; the inner skin is 4 mm in)
  // lies on both bodies' shapes to within the boxes' polygon sag r (1 - cos(pi / n)) (a ring
  // of n = 2 pi r / w flat boxes, w the default wall_box_width), the chords' tolerance and 1 mm of the noise's scatter.
  double rmax = 0;  // the side's outer radius (the handle's boxes, 3 cm out, left out)
  for (const Eigen::Vector3d& v : banded.mesh.vertices)
    if (std::hypot(v.x(), v.y()) < 0.09) rmax = std::max(rmax, std::hypot(v.x(), v.y()));
  const double sag = rmax * (1.0 - std::cos(kPi / std::round(2.0 * kPi * rmax / ProxyOptions{}.wall_box_width)));
  int checked = 0;
  for (const Eigen::Vector3d& v : banded.mesh.vertices) {
    const double q = std::hypot(v.x(), v.y());
    if (q < rmax - 0.003 || q > rmax || v.z() < 0.01 || v.z() > 0.19) continue;
    for (const Object* b : {&banded, &chords}) {
      double d = std::numeric_limits<double>::infinity();
      for (const Shape& sh : b->shapes) d = std::min(d, signed_distance(sh, v));
      EXPECT_LT(std::abs(d), sag + 0.0015 + 0.001) << "vertex " << v.transpose();
    }
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(Proxy, WallBoxWidthOnlyChangesTheWallsRings) {
  // The catalogue's walls and the proxy's follow one width (CatalogueOptions, ProxyOptions):
  // at half of it each band's ring has about twice the boxes (round(2 pi r / w)); the mesh,
  // mass, inertia and the handle's voxels are the same.
  const cloud::PointCloud view = cylinder_view(0.1, -0.2, 0.08, 0.2, 0.004, true);
  ProxyOptions w;
  w.wall_box_width = 0.03;
  const Object wide = proxy_from_cloud(view, w);
  ProxyOptions o;
  o.wall_box_width = 0.015;
  const Object fine = proxy_from_cloud(view, o);
  expect_same_body_but_its_shapes(fine, wide);
  auto wall_boxes = [](const Object& b) { return count_shapes(b, Shape::Kind::Box, 0.0085); };
  const int extra = static_cast<int>(fine.shapes.size() - wide.shapes.size());
  EXPECT_EQ(extra, wall_boxes(fine) - wall_boxes(wide));  // nothing but wall boxes added
  EXPECT_GT(wall_boxes(wide), 0);
  EXPECT_NEAR(static_cast<double>(wall_boxes(fine)) / wall_boxes(wide), 2.0, 0.15);
}

TEST(Proxy, RefusesTooFewPointsNonFinitePointsAndBadOptions) {
  cloud::PointCloud few;
  for (int i = 0; i < 9; ++i) few.points.emplace_back(0.05 * std::cos(i), 0.05 * std::sin(i), 0.05);
  EXPECT_THROW(proxy_from_cloud(few), std::invalid_argument);
  cloud::PointCloud on_table = cylinder_view(0, 0, 0.05, 0.004, 0.004, false);  // every point below 5 mm
  EXPECT_THROW(proxy_from_cloud(on_table), std::invalid_argument);
  cloud::PointCloud nan = cylinder_view(0, 0, 0.05, 0.1, 0.004, false);
  nan.points[7].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(proxy_from_cloud(nan), std::invalid_argument);
  ProxyOptions bad;
  bad.areal_density = 0.0;
  try {
    bad.validate();
    FAIL() << "areal_density 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("areal_density"), std::string::npos) << e.what();
  }
  // Each value refused by validate() with a message naming the field.
  auto refused = [](const char* field, double ProxyOptions::*member, std::initializer_list<double> values) {
    for (double v : values) {
      ProxyOptions o;
      o.*member = v;
      try {
        o.validate();
        ADD_FAILURE() << field << " " << v << " accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      }
    }
  };
  const double qnan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  bad = ProxyOptions{};
  bad.band = 0.005;  // under twice the wall
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  refused("wall_chord_tolerance", &ProxyOptions::wall_chord_tolerance, {-0.001, 0.011, qnan});
  refused("wall_box_width", &ProxyOptions::wall_box_width, {0.0, 0.004, 0.11, qnan, inf});
  bad = ProxyOptions{};
  bad.segments = 3;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace basin::objects

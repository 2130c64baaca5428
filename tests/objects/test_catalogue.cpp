// The catalogue against its specification. Oracles: an independent edge count for
// closed, consistently wound meshes; area-weighted random surface samples (fixed seed) for
// shape coverage; the support function over many directions for the rest pose; the
// connected shells of the triangle adjacency with their signed volumes, and brute-force
// line–triangle crossing counts, for "a sealed body has no inner skin, an open vessel keeps
// its inside"; cube meshes written by hand for user meshes (volume, centre and rest pose
// known exactly).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

#include "basin/cloud/sensor.hpp"
#include "basin/core/error.hpp"
#include "basin/core/rng.hpp"
#include "basin/objects/mass_properties.hpp"
#include "basin/objects/mesh_builder.hpp"
#include "basin/objects/object.hpp"

namespace basin::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;
namespace fs = std::filesystem;

bool closed_and_consistent(const cloud::TriangleMesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles)
    for (int i = 0; i < 3; ++i) ++directed[{t[i], t[(i + 1) % 3]}];
  for (const auto& [e, n] : directed)
    if (n != 1 || directed.count({e.second, e.first}) != 1) return false;
  return !m.triangles.empty();
}

// Area-weighted uniform samples on the mesh surface.
std::vector<Eigen::Vector3d> surface_samples(const cloud::TriangleMesh& m, int n, std::uint64_t seed) {
  std::vector<double> cumulative;
  double total = 0.0;
  for (const auto& t : m.triangles) {
    total += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
    cumulative.push_back(total);
  }
  Rng rng(seed);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform(0.0, total);
    const std::size_t k = std::lower_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin();
    const auto& t = m.triangles[std::min(k, m.triangles.size() - 1)];
    double a = rng.uniform(), b = rng.uniform();
    if (a + b > 1) a = 1 - a, b = 1 - b;
    out.push_back(m.vertices[t[0]] + a * (m.vertices[t[1]] - m.vertices[t[0]]) + b * (m.vertices[t[2]] - m.vertices[t[0]]));
  }
  return out;
}

// Signed volume enclosed by (a subset of) the mesh's triangles: Σ a·(b × c) / 6.
double enclosed_volume(const cloud::TriangleMesh& m, const std::vector<int>& triangles) {
  double v = 0.0;
  for (int i : triangles) {
    const auto& t = m.triangles[i];
    v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  }
  return v / 6.0;
}

// The mesh's shells: triangles grouped by edge adjacency (union–find over shared
// undirected edges).
std::vector<std::vector<int>> shells(const cloud::TriangleMesh& m) {
  const int n = static_cast<int>(m.triangles.size());
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::map<std::pair<int, int>, int> first_with_edge;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      int a = m.triangles[i][k], b = m.triangles[i][(k + 1) % 3];
      if (a > b) std::swap(a, b);
      const auto [it, fresh] = first_with_edge.emplace(std::make_pair(a, b), i);
      if (!fresh) parent[find(i)] = find(it->second);
    }
  std::map<int, std::vector<int>> groups;
  for (int i = 0; i < n; ++i) groups[find(i)].push_back(i);
  std::vector<std::vector<int>> out;
  for (auto& [root, members] : groups) out.push_back(std::move(members));
  return out;
}

// How many triangles the segment origin + s·direction, s ∈ (0, length), passes through
// (Möller–Trumbore, brute force over every triangle).
int crossings(const cloud::TriangleMesh& m, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
              double length) {
  int count = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]], e1 = m.vertices[t[1]] - a, e2 = m.vertices[t[2]] - a;
    const Eigen::Vector3d p = direction.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-18) continue;
    const Eigen::Vector3d s = origin - a;
    const double u = s.dot(p) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = direction.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    const double range = e2.dot(q) / det;
    if (range > 0.0 && range < length) ++count;
  }
  return count;
}

class EachObject : public ::testing::TestWithParam<std::string> {};

TEST_P(EachObject, MeshIsClosedOutwardAndModest) {
  const Object o = make_object(GetParam());
  EXPECT_EQ(o.name, GetParam());
  EXPECT_TRUE(closed_and_consistent(o.mesh));
  EXPECT_TRUE(is_closed_and_consistent(o.mesh));
  EXPECT_GT(signed_volume(o.mesh), 0.0);
  EXPECT_GT(o.mesh.triangles.size(), 12u);
  EXPECT_LE(o.mesh.triangles.size(), 6000u);  // a few thousand: fast to simulate and ray-cast
  for (const auto& v : o.mesh.vertices) ASSERT_TRUE(v.allFinite());
}

TEST_P(EachObject, HouseholdScaleMassAndInertia) {
  const Object o = make_object(GetParam());
  const Eigen::Vector3d d = o.dimensions();
  // Documented ranges: largest extent 6–50 cm, smallest at least 2 cm, 10 g – 3 kg.
  EXPECT_GE(d.maxCoeff(), 0.06);
  EXPECT_LE(d.maxCoeff(), 0.50);
  EXPECT_GE(d.minCoeff(), 0.02);
  EXPECT_GE(o.mass_kg, 0.01);
  EXPECT_LE(o.mass_kg, 3.0);
  EXPECT_LT((o.bounds_max - o.mesh.max_corner()).norm() + (o.bounds_min - o.mesh.min_corner()).norm(), 1e-15);
  EXPECT_TRUE((o.centre_of_mass.array() > o.bounds_min.array()).all());
  EXPECT_TRUE((o.centre_of_mass.array() < o.bounds_max.array()).all());
  // A physical inertia tensor: symmetric, positive definite, triangle inequality.
  EXPECT_LT((o.inertia - o.inertia.transpose()).norm(), 1e-12 * o.inertia.norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(o.inertia);
  const Eigen::Vector3d l = eig.eigenvalues();
  EXPECT_GT(l.minCoeff(), 0.0);
  EXPECT_LE(l[2], l[0] + l[1] + 1e-12);
  // Mass is the sum of density × volume over parts: the material's mean density must be
  // that of a real material (between wicker and steel).
  const double mean_density = o.mass_kg / o.material_volume_m3;
  EXPECT_GT(mean_density, 150.0);
  EXPECT_LT(mean_density, 8000.0);
  if (o.sealed) {
    // The mesh encloses the whole body, the material is its thin wall: an empty sealed
    // container is much bigger than its material and lighter than water.
    EXPECT_GT(signed_volume(o.mesh), 3.0 * o.material_volume_m3);
    EXPECT_LT(o.mass_kg / signed_volume(o.mesh), 1000.0);
  } else {
    // An open object's mesh is its material.
    EXPECT_NEAR(signed_volume(o.mesh) / o.material_volume_m3, 1.0, 1e-9);
  }
  EXPECT_FALSE(o.description.empty());
  EXPECT_FALSE(o.material.empty());
  EXPECT_FALSE(o.grasp_types.empty());
  for (const auto& g : o.grasp_types) EXPECT_TRUE(g == "rim" || g == "pinch" || g == "handle") << g;
  EXPECT_GT(o.wall_thickness_m, 0.0);
}

TEST_P(EachObject, RestsOnTheTableWithTheCentreOfMassOverTheSupport) {
  const Object o = make_object(GetParam());
  const cloud::TriangleMesh placed = world_mesh(o);
  EXPECT_NEAR(placed.min_corner().z(), 0.0, 1e-12);
  // Support: vertices touching the table. The centre of mass is inside their convex hull
  // by at least a centimetre iff the support function in every direction u exceeds c·u
  // by that much.
  std::vector<Eigen::Vector2d> support;
  for (const auto& v : placed.vertices)
    if (v.z() < 1e-4) support.emplace_back(v.x(), v.y());
  ASSERT_GE(support.size(), 3u);
  const Eigen::Vector3d com = o.table_T_object * o.centre_of_mass;
  double oracle = 1e9;
  for (int k = 0; k < 720; ++k) {
    const Eigen::Vector2d u(std::cos(kPi * k / 360), std::sin(kPi * k / 360));
    double h = -1e9;
    for (const auto& s : support) h = std::max(h, s.dot(u));
    oracle = std::min(oracle, h - com.head<2>().dot(u));
  }
  EXPECT_GT(oracle, 0.01);
  EXPECT_NEAR(support_margin(o), oracle, 1e-4);
  EXPECT_GT(com.z(), 0.0);
  // The simulator shapes stand on the same table: none below it, the lowest touching it.
  double lowest = 1e9;
  for (const auto& s : o.shapes) {
    Eigen::Vector3d lo, hi;
    shape_bounds(s, lo, hi);
    lowest = std::min(lowest, (o.table_T_object * lo).z());
    EXPECT_GT((o.table_T_object * lo).z(), -5e-4) << kind_name(s.kind);
  }
  EXPECT_LT(lowest, 5e-4);
}

// The object's shapes stay within its bounding box (3 mm of slack) and reach every surface
// sample to within 3 mm.
void expect_shapes_cover_the_surface(const Object& o) {
  ASSERT_FALSE(o.shapes.empty());
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(0.003);
  for (const auto& s : o.shapes) {
    Eigen::Vector3d lo, hi;
    shape_bounds(s, lo, hi);
    EXPECT_TRUE(((lo - (o.bounds_min - pad)).array() >= 0).all()) << kind_name(s.kind) << " below " << lo.transpose();
    EXPECT_TRUE((((o.bounds_max + pad) - hi).array() >= 0).all()) << kind_name(s.kind) << " above " << hi.transpose();
  }
  double worst = 0.0;
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  for (const auto& p : surface_samples(o.mesh, 1500, 11)) {
    double best = 1e9;
    for (const auto& s : o.shapes) best = std::min(best, signed_distance(s, p));
    if (best > worst) worst = best, at = p;
  }
  ::testing::Test::RecordProperty("worst_surface_to_shape_mm", std::to_string(worst * 1000));
  EXPECT_LT(worst, 0.003) << "surface point " << at.transpose() << " is " << worst * 1000 << " mm from every shape";
}

TEST_P(EachObject, ShapesCoverTheSurfaceAndStayInItsBox) { expect_shapes_cover_the_surface(make_object(GetParam())); }

// The walls of every width studied (3 cm, the width of the earlier results; 1.5 and
// 0.75 cm) cover the surface as the default ones do.
TEST_P(EachObject, OtherWallBoxWidthsCoverTheSurfaceToo) {
  for (double w : {0.03, 0.015, 0.0075}) {
    CatalogueOptions o;
    o.wall_box_width = w;
    SCOPED_TRACE("wall_box_width " + std::to_string(w));
    expect_shapes_cover_the_surface(make_object(GetParam(), o));
  }
}

// The wall's rings of boxes (boxes as thick as the wall, off the axis), keyed by their
// centres' height and radius (µm): how many boxes each has.
std::map<std::pair<long, long>, int> wall_rings(const Object& o) {
  std::map<std::pair<long, long>, int> rings;
  for (const Shape& s : o.shapes) {
    const Eigen::Vector3d& c = s.object_T_shape.position;
    if (s.kind == Shape::Kind::Box && std::abs(s.size.z() - o.wall_thickness_m) < 1e-9 && c.head<2>().norm() > 1e-6)
      ++rings[{std::lround(c.z() * 1e6), std::lround(c.head<2>().norm() * 1e6)}];
  }
  return rings;
}

// CatalogueOptions::wall_box_width changes the wall's rings and nothing else: the same mesh,
// mass, centre of mass and inertia, the same other shapes, the same rings (heights and radii)
// each with boxes about half as wide at half the width — n boxes round(2 pi r / w), so at w/2
// round(2x) against 2 round(x): within one — unless the default's ring is at the 12-box floor.
TEST_P(EachObject, WallBoxWidthChangesOnlyTheWallsRings) {
  CatalogueOptions wide;
  wide.wall_box_width = 0.03;
  const Object a = make_object(GetParam(), wide);
  CatalogueOptions half;
  half.wall_box_width = 0.015;
  const Object b = make_object(GetParam(), half);
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i) ASSERT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]);
  EXPECT_EQ(a.mass_kg, b.mass_kg);
  EXPECT_EQ(a.centre_of_mass, b.centre_of_mass);
  EXPECT_EQ(a.inertia, b.inertia);
  const auto ra = wall_rings(a), rb = wall_rings(b);
  ASSERT_EQ(ra.size(), rb.size());
  int boxes_a = 0, boxes_b = 0;
  for (const auto& [key, n] : ra) {
    ASSERT_TRUE(rb.count(key)) << "ring at z " << key.first << " um, r " << key.second << " um";
    const int m = rb.at(key);
    if (n > 12) {
      EXPECT_LE(std::abs(m - 2 * n), 1) << "ring at z " << key.first << " um: " << n << " then " << m;
    } else {
      EXPECT_GE(m, 12);
    }
    boxes_a += n;
    boxes_b += m;
  }
  EXPECT_EQ(a.shapes.size() - boxes_a, b.shapes.size() - boxes_b);  // the other shapes: as many
  if (!a.sealed && !ra.empty()) {
    EXPECT_GT(boxes_b, boxes_a);
  }
}

// The mesh is the object's real surface. A sealed body (no opening to the outside) is its
// outer skin only: no shell of the mesh is a void (an inward-facing inner skin has negative
// enclosed volume), and a line through the body crosses the surface twice (in, out). An
// open vessel keeps its inside: the same line crosses its wall twice on each side (outer
// skin, inner skin, inner skin, outer skin). The line runs nearly along y (handles and
// spouts point along x) through the axis at mid-height of the bounding box, slightly
// skewed so it meets no mesh edge.
TEST_P(EachObject, SealedBodiesHaveNoInnerSkinOpenVesselsKeepTheirInside) {
  const Object o = make_object(GetParam());
  const std::string prefix = o.sealed ? "sealed: " : "open: ";
  EXPECT_EQ(o.description.rfind(prefix, 0), 0u) << o.description;
  const auto parts = shells(o.mesh);
  ASSERT_FALSE(parts.empty());
  for (const auto& part : parts) EXPECT_GT(enclosed_volume(o.mesh, part), 0.0) << part.size() << " triangles";
  const Eigen::Vector3d direction = Eigen::Vector3d(0.0123, 1.0, 0.0031).normalized();
  const double z = 0.5 * (o.bounds_min.z() + o.bounds_max.z()) + 0.00071;
  const Eigen::Vector3d origin = Eigen::Vector3d(0.0013, 0.0, z) - 1.0 * direction;
  EXPECT_EQ(crossings(o.mesh, origin, direction, 2.0), o.sealed ? 2 : 4);
}

TEST_P(EachObject, IsDeterministic) {
  const Object a = make_object(GetParam()), b = make_object(GetParam());
  ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
  for (std::size_t i = 0; i < a.mesh.vertices.size(); ++i) ASSERT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]);
  EXPECT_EQ(a.mass_kg, b.mass_kg);
  EXPECT_EQ(a.shapes.size(), b.shapes.size());
}

INSTANTIATE_TEST_SUITE_P(Catalogue, EachObject, ::testing::ValuesIn(catalogue_names()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(Catalogue, SetsNamesAndCounts) {
  const auto& names = catalogue_names();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  EXPECT_GE(catalogue_names("test").size(), 15u);
  EXPECT_EQ(catalogue_names("train"), (std::vector<std::string>{"colander", "saucepan"}));
  EXPECT_TRUE(catalogue_names("nosuch").empty());
  std::size_t with_rim_or_handle = 0;
  for (const auto& name : names) {
    EXPECT_TRUE(is_catalogue_name(name));
    const Object o = make_object(name);
    EXPECT_TRUE(o.set == "train" || o.set == "test" || o.set == "extra" || o.set == "dev") << name;
    const auto& g = o.grasp_types;
    if (o.set == "test" && (std::count(g.begin(), g.end(), "rim") || std::count(g.begin(), g.end(), "handle")))
      ++with_rim_or_handle;
  }
  EXPECT_GE(with_rim_or_handle, 12u);
  EXPECT_FALSE(is_catalogue_name("Colander"));
  // The dev set: open vessels like the test set's, each with a rim or a handle grasp.
  EXPECT_GE(catalogue_names("dev").size(), 12u);
  for (const auto& name : catalogue_names("dev")) {
    const Object o = make_object(name);
    EXPECT_FALSE(o.sealed) << name;
    const auto& g = o.grasp_types;
    EXPECT_TRUE(std::count(g.begin(), g.end(), "rim") || std::count(g.begin(), g.end(), "handle")) << name;
  }
}

// The dev set reaches both ends of the test set's masses (the light and the heavy
// vessel are there so that a change decided on dev is tried where the proxy's one mass prior is
// most wrong): its lightest within 10 % of the test set's lightest or lighter, its heaviest
// within 25 % of the test set's heaviest or heavier.
TEST(Catalogue, TheDevSetSpansTheTestSetsMasses) {
  const auto range = [](const std::vector<std::string>& names) {
    double lo = 1e9, hi = 0.0;
    for (const auto& name : names) {
      const double m = make_object(name).mass_kg;
      lo = std::min(lo, m);
      hi = std::max(hi, m);
    }
    return std::pair<double, double>(lo, hi);
  };
  const auto [test_lo, test_hi] = range(catalogue_names("test"));
  const auto [dev_lo, dev_hi] = range(catalogue_names("dev"));
  EXPECT_LE(dev_lo, 1.10 * test_lo) << dev_lo << " kg against " << test_lo;
  EXPECT_GE(dev_hi, 0.75 * test_hi) << dev_hi << " kg against " << test_hi;
}

TEST(Catalogue, ThePapersTestObjectsTheValidationSetAndTheDevSetPartitionTheCatalogue) {
  // paper_test_names: the first 15 test objects, in catalogue order; validation_names: the
  // training, extra and remaining test objects, training objects first; the dev set: the
  // rest. Together they are the catalogue, with no overlap.
  const std::vector<std::string> paper = paper_test_names(), validation = validation_names();
  const std::vector<std::string> test = catalogue_names("test");
  ASSERT_EQ(paper.size(), kPaperTestObjects);
  EXPECT_TRUE(std::equal(paper.begin(), paper.end(), test.begin()));
  EXPECT_EQ(std::vector<std::string>(validation.begin(), validation.begin() + 2), catalogue_names("train"));
  std::set<std::string> both(paper.begin(), paper.end());
  for (const std::string& n : validation) EXPECT_TRUE(both.insert(n).second) << n << " is in two sets";
  const std::vector<std::string> dev = catalogue_names("dev");
  for (const std::string& n : dev) EXPECT_TRUE(both.insert(n).second) << n << " is in two sets";
  const auto& all = catalogue_names();
  EXPECT_EQ(both, std::set<std::string>(all.begin(), all.end()));
  EXPECT_EQ(validation.size() + paper.size() + dev.size(), all.size());
}

TEST(Catalogue, UnknownNameListsTheValidOnes) {
  try {
    make_object("teacup");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'teacup'"), std::string::npos);
    for (const auto& name : catalogue_names()) EXPECT_NE(what.find(name), std::string::npos) << name;
  }
}

TEST(Catalogue, WallBoxWidthOutOfRangeIsRefusedAndTheDefaultIsTheCatalogues) {
  for (double w : {0.0, 0.001, 0.2, -0.03, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    CatalogueOptions o;
    o.wall_box_width = w;
    try {
      make_object("tea_mug", o);
      FAIL() << "no exception for " << w;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("wall_box_width"), std::string::npos) << e.what();
    }
  }
  // A call with another width leaves the next default call as it was (the width is the call's).
  const Object before = make_object("pail");
  CatalogueOptions fine;
  fine.wall_box_width = kMinWallBoxWidth;  // finer than the default
  EXPECT_GT(make_object("pail", fine).shapes.size(), before.shapes.size());
  const Object after = make_object("pail", CatalogueOptions{});
  ASSERT_EQ(before.shapes.size(), after.shapes.size());
  for (std::size_t i = 0; i < before.shapes.size(); ++i) {
    EXPECT_EQ(before.shapes[i].size, after.shapes[i].size);
    EXPECT_EQ(before.shapes[i].object_T_shape.position, after.shapes[i].object_T_shape.position);
  }
}

TEST(Catalogue, TrainingObjectsMatchThePaper) {
  const Object colander = make_object("colander");
  const Object saucepan = make_object("saucepan");
  // The colander's bowl is about 24 cm across (its handles stick out along x); the
  // saucepan's pot 16–20 cm (its handle along x).
  EXPECT_NEAR(colander.dimensions().y(), 0.24, 0.015);
  EXPECT_GT(colander.dimensions().x(), colander.dimensions().y());
  EXPECT_GE(saucepan.dimensions().y(), 0.16);
  EXPECT_LE(saucepan.dimensions().y(), 0.20);
  EXPECT_GT(saucepan.dimensions().x(), 0.30);  // one long handle
  // Perforated: rays straight down through the bowl find holes. Count vertical rays
  // through the bowl region that pass the wall without a hit.
  const cloud::TriangleMesh world = world_mesh(colander);
  int through = 0, total = 0;
  for (int i = -11; i <= 11; ++i)
    for (int j = -11; j <= 11; ++j) {
      const Eigen::Vector3d origin(0.007 * i, 0.007 * j, 0.2);
      if (origin.head<2>().norm() > 0.08) continue;
      ++total;
      if (cloud::cast_ray(world, origin, -Eigen::Vector3d::UnitZ(), 0.3) < 0) ++through;
    }
  EXPECT_GT(through, 0) << total;
  EXPECT_LT(through, total / 2);
}

// The test set's condition (the paper's "typically less than 25 %"), which the dev set meets
// too: it stands in for the test set.
TEST(Catalogue, DefaultViewOfEveryTestAndDevObjectSeesUnderThirtyPercent) {
  std::vector<std::string> names = catalogue_names("test");
  for (const auto& name : catalogue_names("dev")) names.push_back(name);
  for (const auto& name : names) {
    const Object o = make_object(name);
    const double c = cloud::visible_area_fraction(world_mesh(o), camera_looking_at(o));
    RecordProperty("coverage_" + name, std::to_string(c));
    EXPECT_GT(c, 0.05) << name;
    EXPECT_LT(c, 0.30) << name;
  }
}

// The extra set holds what a single view sees too much of (object.hpp).
TEST(Catalogue, DefaultViewOfEveryExtraObjectSeesThirtyPercentOrMore) {
  for (const auto& name : catalogue_names("extra")) {
    const Object o = make_object(name);
    const double c = cloud::visible_area_fraction(world_mesh(o), camera_looking_at(o));
    RecordProperty("coverage_" + name, std::to_string(c));
    EXPECT_GE(c, 0.30) << name;
    EXPECT_LT(c, 0.75) << name;
  }
}

TEST(Catalogue, SameSeedSameCloud) {
  const Object o = make_object("mug_round");
  const cloud::CameraParams camera = camera_looking_at(o);
  EXPECT_NEAR(camera.target.z(), 0.5 * o.dimensions().z(), 1e-12);
  Rng a(42), b(42), c(43);
  const cloud::SensedCloud x = cloud::sense(world_mesh(o), camera, a);
  const cloud::SensedCloud y = cloud::sense(world_mesh(o), camera, b);
  const cloud::SensedCloud z = cloud::sense(world_mesh(o), camera, c);
  ASSERT_GT(x.cloud.points.size(), 500u);
  ASSERT_EQ(x.cloud.points.size(), y.cloud.points.size());
  for (std::size_t i = 0; i < x.cloud.points.size(); ++i) ASSERT_EQ(x.cloud.points[i], y.cloud.points[i]);
  EXPECT_EQ(x.coverage, y.coverage);
  bool differs = x.cloud.points.size() != z.cloud.points.size();
  for (std::size_t i = 0; !differs && i < x.cloud.points.size(); ++i) differs = x.cloud.points[i] != z.cloud.points[i];
  EXPECT_TRUE(differs);
  // Every sensed point lies on the object (within the noise): near some shape.
  for (std::size_t i = 0; i < x.cloud.points.size(); i += 10) {
    double best = 1e9;
    for (const auto& s : o.shapes) best = std::min(best, std::abs(signed_distance(s, x.cloud.points[i])));
    EXPECT_LT(best, 0.005);
  }
}

// ---- user meshes -----------------------------------------------------------------

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("basin_test_objects_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A cube of side `side` (file units) centred at `centre`, outward or inward wound, and
// optionally without its top face.
void write_cube_obj(const fs::path& path, double side, const Eigen::Vector3d& centre, bool inward, bool open_top) {
  std::ofstream out(path);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d v = centre + 0.5 * side * Eigen::Vector3d((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
    out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  }
  // Quads, counter-clockwise from outside (1-based).
  const int faces[6][4] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5}, {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}};
  for (int f = 0; f < 6; ++f) {
    if (open_top && f == 1) continue;  // z = +side/2
    if (inward)
      out << "f " << faces[f][3] << " " << faces[f][2] << " " << faces[f][1] << " " << faces[f][0] << "\n";
    else
      out << "f " << faces[f][0] << " " << faces[f][1] << " " << faces[f][2] << " " << faces[f][3] << "\n";
  }
}

TEST(UserMesh, ClosedCubeIsASolidRestedOnTheTable) {
  const fs::path dir = scratch("cube");
  const fs::path file = dir / "cube.obj";
  write_cube_obj(file, 100.0, Eigen::Vector3d(300, -200, 500), false, false);  // millimetres
  const Object o = object_from_mesh(file.string(), 0.001);
  EXPECT_EQ(o.name, "cube");
  EXPECT_EQ(o.set, "user");
  EXPECT_TRUE(o.shapes.empty());
  EXPECT_NEAR(o.mass_kg, 1000.0 * 0.001, 1e-9);  // 1 litre at 1000 kg/m³
  EXPECT_NEAR(o.material_volume_m3, 0.001, 1e-12);
  EXPECT_FALSE(o.sealed);
  EXPECT_LT((o.centre_of_mass - Eigen::Vector3d(0.3, -0.2, 0.5)).norm(), 1e-12);
  const double i = 1.0 * (0.01 + 0.01) / 12;  // m (a² + a²) / 12
  EXPECT_LT((o.inertia - Eigen::Vector3d(i, i, i).asDiagonal().toDenseMatrix()).norm(), 1e-12);
  // Rest pose: lowest point on the table, bounding box centred over the origin.
  const cloud::TriangleMesh placed = world_mesh(o);
  EXPECT_NEAR(placed.min_corner().z(), 0.0, 1e-12);
  EXPECT_NEAR(placed.max_corner().z(), 0.1, 1e-12);
  EXPECT_NEAR(placed.min_corner().x(), -0.05, 1e-12);
  EXPECT_NEAR(placed.max_corner().y(), 0.05, 1e-12);
  EXPECT_NEAR(support_margin(o), 0.05, 1e-12);
  // One view of a cube from above a corner sees its top and two sides: 3 of 6 faces.
  const cloud::CameraParams camera = camera_looking_at(o);
  EXPECT_LT((camera.target - Eigen::Vector3d(0, 0, 0.05)).norm(), 1e-12);
  EXPECT_NEAR(cloud::visible_area_fraction(placed, camera), 0.5, 0.01);
}

TEST(UserMesh, InwardWoundCubeIsFlippedAndOpenMeshIsAShell) {
  const fs::path dir = scratch("cubes");
  write_cube_obj(dir / "inward.obj", 0.1, Eigen::Vector3d::Zero(), true, false);
  write_cube_obj(dir / "open.obj", 0.1, Eigen::Vector3d::Zero(), false, true);
  const Object inward = object_from_mesh((dir / "inward.obj").string());
  EXPECT_NEAR(inward.mass_kg, 1.0, 1e-9);
  EXPECT_GT(signed_volume(inward.mesh), 0.0);
  const Object open = object_from_mesh((dir / "open.obj").string(), 1.0, 500.0);
  EXPECT_FALSE(is_closed_and_consistent(open.mesh));
  EXPECT_NEAR(open.mass_kg, 500.0 * 0.002 * 5 * 0.01, 1e-12);  // five 10 cm faces, 2 mm thick
  EXPECT_NEAR(open.centre_of_mass.z(), -0.05 * 1.0 / 5.0, 1e-12);  // sides at 0, bottom at −0.05
  EXPECT_NEAR(world_mesh(open).min_corner().z(), 0.0, 1e-12);
}

TEST(UserMesh, BadFilesAndArguments) {
  const fs::path dir = scratch("bad");
  EXPECT_THROW(object_from_mesh((dir / "missing.obj").string()), FileError);
  std::ofstream(dir / "empty.obj") << "# nothing\n";
  EXPECT_THROW(object_from_mesh((dir / "empty.obj").string()), FileError);
  write_cube_obj(dir / "cube.obj", 0.1, Eigen::Vector3d::Zero(), false, false);
  EXPECT_THROW(object_from_mesh((dir / "cube.obj").string(), -1.0), std::invalid_argument);
  EXPECT_THROW(object_from_mesh((dir / "cube.obj").string(), 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(object_from_mesh(cloud::TriangleMesh{}, "nothing"), std::invalid_argument);
}

// A closed box of extents (a, b, c) along the mesh's x, y, z, corner at the origin.
cloud::TriangleMesh box_at_origin(double a, double b, double c) {
  cloud::TriangleMesh m = box_mesh(Eigen::Vector3d(a, b, c));
  for (Eigen::Vector3d& v : m.vertices) v += 0.5 * Eigen::Vector3d(a, b, c);
  return m;
}

TEST(UserMesh, UpAxisTurnsTheNamedAxisUpAndKeepsTheWinding) {
  const double a = 0.05, b = 0.08, c = 0.13;  // distinct extents tell the axes apart
  const cloud::TriangleMesh box = box_at_origin(a, b, c);
  // Each name: the extents after the turn, (x, y, z), and where the mesh's +axis goes.
  struct Case {
    std::string up;
    Eigen::Vector3d dims;
    Eigen::Vector3d axis;  // the named axis in the mesh's frame
  };
  const Case cases[] = {{"+z", {a, b, c}, {0, 0, 1}}, {"z", {a, b, c}, {0, 0, 1}},   {"-z", {a, b, c}, {0, 0, -1}},
                        {"+y", {a, c, b}, {0, 1, 0}}, {"y", {a, c, b}, {0, 1, 0}},   {"-y", {a, c, b}, {0, -1, 0}},
                        {"+x", {c, b, a}, {1, 0, 0}}, {"x", {c, b, a}, {1, 0, 0}},   {"-x", {c, b, a}, {-1, 0, 0}}};
  for (const Case& k : cases) {
    SCOPED_TRACE(k.up);
    const Eigen::Matrix3d r = up_axis_rotation(k.up);
    EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-15);  // proper: a closed mesh stays outward-wound
    EXPECT_LT((r * k.axis - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
    MeshImport import;
    import.up = k.up;
    const Object o = object_from_mesh(box, "box", import);
    EXPECT_LT((o.dimensions() - k.dims).norm(), 1e-12);
    EXPECT_TRUE(is_closed_and_consistent(o.mesh));
    EXPECT_GT(signed_volume(o.mesh), 0.0);
    EXPECT_NEAR(o.mass_kg, 1000.0 * a * b * c, 1e-12);  // a solid either way
    EXPECT_NEAR(world_mesh(o).min_corner().z(), 0.0, 1e-12);
    EXPECT_NEAR(world_mesh(o).max_corner().z(), k.dims.z(), 1e-12);
  }
  EXPECT_THROW(up_axis_rotation("w"), std::invalid_argument);
  EXPECT_THROW(up_axis_rotation("+Z"), std::invalid_argument);
  MeshImport bad;
  bad.up = "up";
  EXPECT_THROW(object_from_mesh(box, "box", bad), std::invalid_argument);
}

TEST(UserMesh, GivenMassSetsTheDensityAndScalesTheInertia) {
  const double s = 0.1;
  const cloud::TriangleMesh cube = box_at_origin(s, s, s);
  MeshImport import;
  import.mass_kg = 0.25;
  const Object heavy = object_from_mesh(cube, "cube", import);
  const Object plain = object_from_mesh(cube, "cube");
  EXPECT_NEAR(plain.mass_kg, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(heavy.mass_kg, 0.25);
  const double i = 0.25 * (s * s + s * s) / 12;  // m (a² + a²) / 12, the solid cube's
  EXPECT_LT((heavy.inertia - Eigen::Vector3d(i, i, i).asDiagonal().toDenseMatrix()).norm(), 1e-15);
  EXPECT_LT((heavy.centre_of_mass - plain.centre_of_mass).norm(), 1e-15);
  EXPECT_NE(heavy.material.find("0.25 kg (250 kg/m^3)"), std::string::npos) << heavy.material;
  // An open mesh (a shell) takes the given mass the same way.
  cloud::TriangleMesh open = cube;
  open.triangles.pop_back();
  const Object shell = object_from_mesh(open, "shell", import);
  EXPECT_FALSE(is_closed_and_consistent(shell.mesh));
  EXPECT_DOUBLE_EQ(shell.mass_kg, 0.25);
  for (double m : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    import.mass_kg = m;
    EXPECT_THROW(object_from_mesh(cube, "cube", import), std::invalid_argument) << m;
  }
}

TEST(UserMesh, AMeshInTheWrongUnitsIsRefusedNamingTheFileAndItsSize) {
  const fs::path dir = scratch("units");
  write_cube_obj(dir / "cube_mm.obj", 100.0, Eigen::Vector3d::Zero(), false, false);  // 100 mm, written in mm
  try {
    object_from_mesh((dir / "cube_mm.obj").string());
    FAIL() << "a 100 m cube was accepted";
  } catch (const FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cube_mm.obj: mesh 'cube_mm' spans 100 m"), std::string::npos) << what;
    EXPECT_NE(what.find("needs scale 0.001"), std::string::npos) << what;
  }
  EXPECT_NEAR(object_from_mesh((dir / "cube_mm.obj").string(), 0.001).dimensions().z(), 0.1, 1e-12);
  // The bounds themselves are accepted; just beyond them is not.
  EXPECT_NO_THROW(object_from_mesh(box_at_origin(kMaxUserExtent, 0.1, 0.1), "long"));
  EXPECT_NO_THROW(object_from_mesh(box_at_origin(kMinUserExtent, kMinUserExtent, kMinUserExtent), "bead"));
  EXPECT_THROW(object_from_mesh(box_at_origin(1.001 * kMaxUserExtent, 0.1, 0.1), "longer"), std::invalid_argument);
  EXPECT_THROW(object_from_mesh(box_at_origin(0.004, 0.004, 0.004), "speck"), std::invalid_argument);
  MeshImport import;
  import.scale = 0.01;  // a 1.2 m mesh in centimetres
  EXPECT_NEAR(object_from_mesh(box_at_origin(1.2, 0.5, 0.5), "cm", import).dimensions().x(), 0.012, 1e-12);
}

}  // namespace
}  // namespace basin::objects

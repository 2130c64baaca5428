// Link geometry against brute force on densely sampled surfaces: signed distances, closest
// points, normals, the penetration of a cloud (linear scan and grid), and the exported mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <vector>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/core/rng.hpp"
#include "basin/hand/geometry.hpp"
#include "basin/hand/synergy.hpp"
#include "hand_test_util.hpp"

namespace basin::hand {
namespace {

using test::random_pose;
using test::softhand;

/// Points on a shape's surface (shape frame), no two neighbours further than ~spacing apart.
std::vector<Eigen::Vector3d> sample_surface(const Shape& s, double spacing) {
  std::vector<Eigen::Vector3d> out;
  const auto steps = [&](double length) {
    return std::max(1, static_cast<int>(std::ceil(length / spacing)));
  };
  switch (s.type) {
    case ShapeType::kBox: {
      const Eigen::Vector3d& h = s.half_extents;
      for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        const int nu = steps(2 * h[u]), nv = steps(2 * h[v]);
        for (int side = -1; side <= 1; side += 2)
          for (int i = 0; i <= nu; ++i)
            for (int j = 0; j <= nv; ++j) {
              Eigen::Vector3d p;
              p[axis] = side * h[axis];
              p[u] = -h[u] + 2 * h[u] * i / nu;
              p[v] = -h[v] + 2 * h[v] * j / nv;
              out.push_back(p);
            }
      }
      break;
    }
    case ShapeType::kSphere: {  // Fibonacci sphere
      const int n =
          std::max(50, static_cast<int>(4 * M_PI * s.radius * s.radius / (spacing * spacing)));
      const double golden = M_PI * (3.0 - std::sqrt(5.0));
      for (int i = 0; i < n; ++i) {
        const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
        out.emplace_back(s.radius * r * std::cos(golden * i), s.radius * r * std::sin(golden * i),
                         s.radius * z);
      }
      break;
    }
    case ShapeType::kCylinder: {
      const int na = steps(2 * M_PI * s.radius), nz = steps(2 * s.half_length);
      for (int i = 0; i < na; ++i)
        for (int j = 0; j <= nz; ++j) {
          const double a = 2 * M_PI * i / na;
          out.emplace_back(s.radius * std::cos(a), s.radius * std::sin(a),
                           -s.half_length + 2 * s.half_length * j / nz);
        }
      const int nr = steps(s.radius);
      for (int side = -1; side <= 1; side += 2)
        for (int k = 0; k <= nr; ++k) {
          const double rho = s.radius * k / nr;
          const int nk = std::max(1, steps(2 * M_PI * rho));
          for (int i = 0; i < nk; ++i) {
            const double a = 2 * M_PI * i / nk;
            out.emplace_back(rho * std::cos(a), rho * std::sin(a), side * s.half_length);
          }
        }
      break;
    }
  }
  return out;
}

/// Independent inside predicate (closed shape).
bool inside(const Shape& s, const Eigen::Vector3d& p) {
  switch (s.type) {
    case ShapeType::kBox:
      return (p.cwiseAbs().array() <= s.half_extents.array()).all();
    case ShapeType::kSphere:
      return p.squaredNorm() <= s.radius * s.radius;
    case ShapeType::kCylinder:
      return p.x() * p.x() + p.y() * p.y() <= s.radius * s.radius &&
             std::abs(p.z()) <= s.half_length;
  }
  return false;
}

double nearest(const std::vector<Eigen::Vector3d>& samples, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& s : samples) best = std::min(best, (s - p).squaredNorm());
  return std::sqrt(best);
}

std::vector<Shape> test_shapes() {
  Shape box;
  box.type = ShapeType::kBox;
  box.half_extents = Eigen::Vector3d(0.0125, 0.00675, 0.0095);
  Shape sphere;
  sphere.type = ShapeType::kSphere;
  sphere.radius = 0.011;
  Shape cylinder;
  cylinder.type = ShapeType::kCylinder;
  cylinder.radius = 0.009;
  cylinder.half_length = 0.014;
  return {box, sphere, cylinder};
}

constexpr double kSpacing = 2.5e-4;                  // 0.25 mm between surface samples
constexpr double kSampleTolerance = 0.8 * kSpacing;  // the sampling's worst error (≤ spacing/√2)

TEST(Geometry, ShapeSignedDistanceAndClosestPointMatchDenseSampling) {
  Rng rng(41);
  for (const Shape& shape : test_shapes()) {
    const std::vector<Eigen::Vector3d> samples = sample_surface(shape, kSpacing);
    int inside_count = 0;
    for (int trial = 0; trial < 300; ++trial) {
      const Eigen::Vector3d p(rng.uniform(-0.025, 0.025), rng.uniform(-0.025, 0.025),
                              rng.uniform(-0.025, 0.025));
      const SurfacePoint sp = closest_point_on_shape(shape, p);
      const bool in = inside(shape, p);
      inside_count += in;
      const double brute = nearest(samples, p);
      EXPECT_NEAR(sp.signed_distance, in ? -brute : brute, kSampleTolerance)
          << "shape " << int(shape.type);
      // the closest point is on the surface and at |sd| from p
      EXPECT_LT(nearest(samples, sp.point), kSpacing);
      EXPECT_NEAR((sp.point - p).norm(), std::abs(sp.signed_distance), 1e-12);
      EXPECT_NEAR(sp.normal.norm(), 1.0, 1e-12);
    }
    EXPECT_GT(inside_count, 10);  // the random points test both branches
  }
}

TEST(Geometry, NormalIsTheGradientOfTheSignedDistance) {
  Rng rng(43);
  const double h = 1e-7;
  for (const Shape& shape : test_shapes()) {
    int checked = 0;
    for (int trial = 0; trial < 500; ++trial) {
      const Eigen::Vector3d p(rng.uniform(-0.025, 0.025), rng.uniform(-0.025, 0.025),
                              rng.uniform(-0.025, 0.025));
      Eigen::Vector3d grad;
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * h;
        grad[i] = (closest_point_on_shape(shape, p + e).signed_distance -
                   closest_point_on_shape(shape, p - e).signed_distance) /
                  (2 * h);
      }
      if (std::abs(grad.norm() - 1.0) > 1e-4)
        continue;  // on a medial surface (inside, equidistant faces)
      EXPECT_LT((grad - closest_point_on_shape(shape, p).normal).norm(), 1e-5);
      ++checked;
    }
    EXPECT_GT(checked, 400);
  }
}

TEST(Geometry, LinkQueriesOnThePosedHandMatchDenseSampling) {
  const HandModel& m = softhand();
  Rng rng(47);
  HandData d(m);
  forward_kinematics(m, d, random_pose(rng, 0.2), free_space_closing(m, 0.6));
  for (const char* name : {"index_distal", "thumb_knuckle", "wrist"}) {
    const int link = m.link_index(name);
    std::vector<std::vector<Eigen::Vector3d>> world_samples;
    std::vector<Pose> world_T_shapes;
    for (const Shape& s : m.link(link).shapes) {
      const Pose world_T_shape = d.world_T_link[static_cast<std::size_t>(link)] * s.link_T_shape;
      world_T_shapes.push_back(world_T_shape);
      std::vector<Eigen::Vector3d> w;
      for (const Eigen::Vector3d& p : sample_surface(s, kSpacing)) w.push_back(world_T_shape * p);
      world_samples.push_back(w);
    }
    const Eigen::Vector3d centre = world_T_shapes[0].position;
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 150; ++i)
      points.push_back(centre + Eigen::Vector3d(rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03),
                                                rng.uniform(-0.03, 0.03)));
    std::vector<SurfacePoint> batch;
    closest_points_on_link(m, d, link, points, batch);
    ASSERT_EQ(batch.size(), points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      // union of shapes: min over shapes of their own signed distance
      double expected = std::numeric_limits<double>::infinity();
      for (std::size_t s = 0; s < world_samples.size(); ++s) {
        const double dist = nearest(world_samples[s], points[i]);
        const bool in = inside(m.link(link).shapes[s], world_T_shapes[s].inverse() * points[i]);
        expected = std::min(expected, in ? -dist : dist);
      }
      EXPECT_NEAR(batch[i].signed_distance, expected, kSampleTolerance) << name;
      const SurfacePoint single = closest_point_on_link(m, d, link, points[i]);
      EXPECT_EQ(single.signed_distance, batch[i].signed_distance);
      int nearest_link = -1;
      const double to_hand = signed_distance_to_hand(m, d, points[i], &nearest_link);
      EXPECT_LE(to_hand, batch[i].signed_distance);
      EXPECT_GE(nearest_link, 0);
    }
  }
  EXPECT_THROW(
      closest_point_on_link(m, d, m.link_index("index_inner_roll"), Eigen::Vector3d::Zero()),
      std::invalid_argument);
  EXPECT_THROW(closest_point_on_link(m, d, -1, Eigen::Vector3d::Zero()), std::invalid_argument);
}

/// A cloud around the posed hand: points spread over its bounds and points near its links.
std::vector<Eigen::Vector3d> cloud_around(const HandModel& m, HandData& d, Rng& rng, int n) {
  update_geometry(m, d);
  std::vector<Eigen::Vector3d> cloud;
  const Eigen::Vector3d lo = d.aabb_min.array() - 0.02, hi = d.aabb_max.array() + 0.02;
  for (int i = 0; i < n; ++i) {
    if (i % 2 == 0) {
      cloud.emplace_back(rng.uniform(lo.x(), hi.x()), rng.uniform(lo.y(), hi.y()),
                         rng.uniform(lo.z(), hi.z()));
    } else {
      const PosedShape& s = d.shapes[static_cast<std::size_t>(rng.index(d.shapes.size()))];
      cloud.push_back(s.world_p_shape + Eigen::Vector3d(rng.normal(0, 0.01), rng.normal(0, 0.01),
                                                        rng.normal(0, 0.01)));
    }
  }
  return cloud;
}

TEST(Geometry, PenetrationMatchesBruteForceOnDenseSamples) {
  const HandModel& m = softhand();
  Rng rng(53);
  HandData d(m);
  forward_kinematics(m, d, random_pose(rng, 0.3), free_space_closing(m, 0.4));
  // Brute force: a point is inside a shape by the independent predicate; its depth there is
  // its distance to the shape's sampled surface.
  std::vector<std::vector<Eigen::Vector3d>> samples;
  std::vector<Pose> shape_T_world;
  std::vector<int> shape_link;
  std::vector<const Shape*> shapes;
  for (int l = 0; l < m.num_links(); ++l)
    for (const Shape& s : m.link(l).shapes) {
      const Pose world_T_shape = d.world_T_link[static_cast<std::size_t>(l)] * s.link_T_shape;
      std::vector<Eigen::Vector3d> w;
      for (const Eigen::Vector3d& p : sample_surface(s, 5e-4)) w.push_back(world_T_shape * p);
      samples.push_back(w);
      shape_T_world.push_back(world_T_shape.inverse());
      shape_link.push_back(l);
      shapes.push_back(&s);
    }
  for (int round = 0; round < 3; ++round) {
    const std::vector<Eigen::Vector3d> cloud = cloud_around(m, d, rng, 400);
    double brute_depth = 0.0;
    std::map<int, double> depth_of_point;
    for (std::size_t i = 0; i < cloud.size(); ++i)
      for (std::size_t s = 0; s < shapes.size(); ++s)
        if (inside(*shapes[s], shape_T_world[s] * cloud[i])) {
          const double depth = nearest(samples[s], cloud[i]);
          brute_depth = std::max(brute_depth, depth);
          depth_of_point[static_cast<int>(i)] =
              std::max(depth_of_point[static_cast<int>(i)], depth);
        }
    ASSERT_GT(brute_depth, 0.0);
    const Penetration linear = max_penetration(m, d, cloud);
    EXPECT_NEAR(linear.depth, brute_depth, 0.8 * 5e-4);
    ASSERT_TRUE(depth_of_point.count(linear.point));
    EXPECT_NEAR(depth_of_point[linear.point], linear.depth, 0.8 * 5e-4);
    const PointGrid grid(cloud, 0.01);
    const Penetration gridded = max_penetration(m, d, grid);
    EXPECT_EQ(gridded.depth, linear.depth);
    EXPECT_EQ(gridded.point, linear.point);
    EXPECT_EQ(gridded.link, linear.link);
  }
}

TEST(Geometry, GridAndLinearScanAgreeExactlyOnLargeClouds) {
  const HandModel& m = softhand();
  Rng rng(59);
  HandData d(m);
  for (int trial = 0; trial < 10; ++trial) {
    forward_kinematics(m, d, random_pose(rng, 0.3), free_space_closing(m, rng.uniform()));
    const std::vector<Eigen::Vector3d> cloud = cloud_around(m, d, rng, 5000);
    for (double cell : {0.004, 0.01, 0.05}) {
      const PointGrid grid(cloud, cell);
      const Penetration a = max_penetration(m, d, cloud), b = max_penetration(m, d, grid);
      EXPECT_EQ(a.depth, b.depth);
      EXPECT_EQ(a.point, b.point);
      EXPECT_EQ(a.link, b.link);
      // restricted to some links
      const std::vector<int> fingers = {m.link_index("index_distal"), m.link_index("palm")};
      const Penetration c = max_penetration(m, d, cloud, fingers),
                        e = max_penetration(m, d, grid, fingers);
      EXPECT_EQ(c.depth, e.depth);
      EXPECT_LE(c.depth, a.depth);
      if (c.link >= 0) {
        EXPECT_TRUE(c.link == fingers[0] || c.link == fingers[1]);
      }
    }
  }
  // a cloud far away does not penetrate
  std::vector<Eigen::Vector3d> far(100, Eigen::Vector3d(10, 10, 10));
  const Penetration none = max_penetration(m, d, far);
  EXPECT_EQ(none.depth, 0.0);
  EXPECT_EQ(none.point, -1);
}

// Three links, a box, a sphere and a cylinder, each turned on its own hinge: the grid's
// culling (cells by their centres' depth bound, shapes by their inradius) on every shape type.
constexpr const char* kThreeShapesUrdf = R"(<?xml version="1.0"?>
<robot name="three_shapes">
  <link name="wrist"/>
  <link name="boxy"><collision><origin xyz="0 0 0.01" rpy="0.3 0.2 0.1"/><geometry><box size="0.05 0.012 0.03"/></geometry></collision></link>
  <link name="ball"><collision><origin xyz="0 0.01 0" rpy="0 0 0"/><geometry><sphere radius="0.015"/></geometry></collision></link>
  <link name="rod"><collision><origin xyz="0 0 0.02" rpy="0.7 0 0.4"/><geometry><cylinder radius="0.008" length="0.06"/></geometry></collision></link>
  <joint name="j_boxy" type="revolute"><parent link="wrist"/><child link="boxy"/><origin xyz="0 0 0.03" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="j_ball" type="revolute"><parent link="boxy"/><child link="ball"/><origin xyz="0 0.02 0.03" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="j_rod" type="revolute"><parent link="wrist"/><child link="rod"/><origin xyz="0.03 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
</robot>)";
constexpr const char* kThreeShapesSynergy = R"({"format_version": 1, "wrist_link": "wrist", "actuator_reduction": 1.0,
  "joints": [{"name": "j_boxy", "transmission": 1.0, "stiffness": 1.0}, {"name": "j_ball", "transmission": 1.0, "stiffness": 1.0},
             {"name": "j_rod", "transmission": 1.0, "stiffness": 1.0}],
  "contact_links": ["boxy", "ball", "rod"]})";

TEST(Geometry, GridCullingAgreesExactlyOnEveryShapeType) {
  const HandModel m = HandModel::from_strings(kThreeShapesUrdf, kThreeShapesSynergy);
  Rng rng(60);
  HandData d(m);
  int deep = 0;
  for (int trial = 0; trial < 60; ++trial) {
    Eigen::VectorXd q(3);
    for (int i = 0; i < 3; ++i) q[i] = rng.uniform(-1.5, 1.5);
    forward_kinematics(m, d, random_pose(rng, 0.2), q);
    const std::vector<Eigen::Vector3d> cloud = cloud_around(m, d, rng, trial % 3 == 0 ? 200 : 3000);
    for (double cell : {0.003, 0.007, 0.01, 0.04}) {
      const PointGrid grid(cloud, cell);
      const Penetration a = max_penetration(m, d, cloud), b = max_penetration(m, d, grid);
      EXPECT_EQ(a.depth, b.depth) << "trial " << trial << ", cell " << cell;
      EXPECT_EQ(a.point, b.point) << "trial " << trial << ", cell " << cell;
      EXPECT_EQ(a.link, b.link) << "trial " << trial << ", cell " << cell;
      deep += a.depth > 0.005;
      for (int link = 1; link < m.num_links(); ++link) {
        const Penetration c = max_penetration(m, d, cloud, {link}), e = max_penetration(m, d, grid, {link});
        EXPECT_EQ(c.depth, e.depth) << "link " << link << ", trial " << trial << ", cell " << cell;
        EXPECT_EQ(c.point, e.point) << "link " << link << ", trial " << trial << ", cell " << cell;
      }
    }
  }
  EXPECT_GT(deep, 20) << "the poses must put points deep inside the shapes";
}

TEST(Geometry, PointGridVisitsASupersetOfEachBox) {
  Rng rng(61);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 3000; ++i)
    points.emplace_back(rng.uniform(-0.1, 0.1), rng.uniform(0, 0.3), rng.normal(0, 0.05));
  const PointGrid grid(points, 0.012);
  EXPECT_EQ(grid.size(), points.size());
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a(rng.uniform(-0.15, 0.15), rng.uniform(-0.05, 0.35),
                            rng.uniform(-0.2, 0.2));
    const Eigen::Vector3d b =
        a + Eigen::Vector3d(rng.uniform(0, 0.05), rng.uniform(0, 0.05), rng.uniform(0, 0.05));
    std::multiset<int> visited;
    grid.for_each_near(a, b, [&](const Eigen::Vector3d& p, int index) {
      visited.insert(index);
      EXPECT_EQ(p, points[static_cast<std::size_t>(index)]);
    });
    for (std::size_t i = 0; i < points.size(); ++i) {
      const bool in =
          (points[i].array() >= a.array()).all() && (points[i].array() <= b.array()).all();
      if (in) {
        EXPECT_EQ(visited.count(static_cast<int>(i)), 1u);
      }
    }
    for (int i : visited) EXPECT_EQ(visited.count(i), 1u);
  }
  EXPECT_THROW(PointGrid(points, 0.0), std::invalid_argument);
  points[7].x() = std::nan("");
  try {
    PointGrid bad(points);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("point 7"), std::string::npos);
  }
}

/// Volume by the divergence theorem; and every edge used once in each direction (closed,
/// consistently oriented).
double mesh_volume(const HandMesh& mesh) {
  double v = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles)
    v += mesh.vertices[static_cast<std::size_t>(t[0])].dot(
             mesh.vertices[static_cast<std::size_t>(t[1])].cross(
                 mesh.vertices[static_cast<std::size_t>(t[2])])) /
         6.0;
  return v;
}

bool closed_and_oriented(const HandMesh& mesh) {
  std::map<std::pair<int, int>, int> edges;
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, count] : edges)
    if (count != 1 || edges.count({e.second, e.first}) == 0 || edges.at({e.second, e.first}) != 1)
      return false;
  return true;
}

TEST(Geometry, CollisionMeshIsClosedOutwardAndHasTheShapesVolume) {
  const HandModel& m = softhand();
  Rng rng(67);
  HandData d(m);
  forward_kinematics(m, d, random_pose(rng), free_space_closing(m, 0.5));
  const int segments = 24;
  const HandMesh mesh = collision_mesh(m, d, segments);
  EXPECT_TRUE(closed_and_oriented(mesh));
  double expected = 0.0;
  for (const Link& l : m.links())
    for (const Shape& s : l.shapes)
      expected += s.type == ShapeType::kCylinder
                      ? 0.5 * segments * s.radius * s.radius * std::sin(2 * M_PI / segments) * 2 *
                            s.half_length
                      : s.volume();
  EXPECT_NEAR(mesh_volume(mesh), expected, 1e-12);
  EXPECT_EQ(mesh.triangle_link.size(), mesh.triangles.size());
}

TEST(Geometry, SphereMeshAndPlyFile) {
  const std::string urdf =
      R"(<robot name="ball"><link name="w"/><link name="b"><collision><origin xyz="0.1 0 0"/>
      <geometry><sphere radius="0.02"/></geometry></collision></link>
      <joint name="j" type="prismatic"><parent link="w"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="0" upper="0.1" effort="1" velocity="1"/></joint></robot>)";
  const HandModel ball =
      HandModel::from_strings(urdf, R"({"format_version":1,"wrist_link":"w","actuator_reduction":1,
               "joints":[{"name":"j","transmission":1,"stiffness":1}],"contact_links":["b"]})");
  HandData d(ball);
  forward_kinematics(ball, d, Pose::identity(), Eigen::VectorXd::Constant(1, 0.05));
  const HandMesh mesh = collision_mesh(ball, d, 32);
  EXPECT_TRUE(closed_and_oriented(mesh));
  for (const Eigen::Vector3d& v : mesh.vertices)
    EXPECT_NEAR((v - Eigen::Vector3d(0.1, 0, 0.05)).norm(), 0.02, 1e-12);
  const double volume = mesh_volume(mesh), exact = 4.0 / 3.0 * M_PI * 0.02 * 0.02 * 0.02;
  EXPECT_LT(volume, exact);
  EXPECT_GT(volume, 0.97 * exact);
  // prismatic joint moved the sphere 5 cm up; the penetration of its centre is its radius
  const Penetration p = max_penetration(ball, d, {Eigen::Vector3d(0.1, 0, 0.05)});
  EXPECT_NEAR(p.depth, 0.02, 1e-15);

  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "basin_test_hand_ply";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = (dir / "ball.ply").string();
  save_ply(file, mesh);
  const std::string text = read_file(file);
  EXPECT_EQ(text.rfind("ply\nformat ascii 1.0\n", 0), 0u);
  EXPECT_NE(text.find("element vertex " + std::to_string(mesh.vertices.size()) + "\n"),
            std::string::npos);
  EXPECT_NE(text.find("element face " + std::to_string(mesh.triangles.size()) + "\n"),
            std::string::npos);
  const std::size_t lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  EXPECT_EQ(lines, 10 + mesh.vertices.size() + mesh.triangles.size());  // 10 header lines
  EXPECT_THROW(save_ply((dir / "no_such_dir" / "x.ply").string(), mesh), FileError);
}

}  // namespace
}  // namespace basin::hand

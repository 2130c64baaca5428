#include "basin/objects/shape.hpp"

#include "basin/objects/object.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace basin::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;

Pose segment_pose(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Pose(0.5 * (a + b), Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), (b - a).normalized()));
}

Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

void check_radius(const char* what, double r) {
  if (!(r > 0.0) || !std::isfinite(r)) throw std::invalid_argument(std::string(what) + ": radius must be positive, got " + std::to_string(r));
}

}  // namespace

const char* kind_name(Shape::Kind kind) {
  switch (kind) {
    case Shape::Kind::Box: return "box";
    case Shape::Kind::Capsule: return "capsule";
    case Shape::Kind::Cylinder: return "cylinder";
    case Shape::Kind::Sphere: return "sphere";
    case Shape::Kind::Convex: return "convex";
  }
  return "unknown";
}

Shape make_box(const Pose& object_T_shape, const Eigen::Vector3d& extents) {
  if (!(extents.minCoeff() > 0.0) || !extents.allFinite()) throw std::invalid_argument("make_box: extents must be positive");
  Shape s;
  s.kind = Shape::Kind::Box;
  s.object_T_shape = object_T_shape;
  s.size = extents;
  return s;
}

Shape make_capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  check_radius("make_capsule", radius);
  if ((b - a).norm() < 1e-9) throw std::invalid_argument("make_capsule: the two cap centres coincide");
  Shape s;
  s.kind = Shape::Kind::Capsule;
  s.object_T_shape = segment_pose(a, b);
  s.size = Eigen::Vector3d(radius, (b - a).norm(), 0.0);
  return s;
}

Shape make_cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  check_radius("make_cylinder", radius);
  if ((b - a).norm() < 1e-9) throw std::invalid_argument("make_cylinder: the two end centres coincide");
  Shape s;
  s.kind = Shape::Kind::Cylinder;
  s.object_T_shape = segment_pose(a, b);
  s.size = Eigen::Vector3d(radius, (b - a).norm(), 0.0);
  return s;
}

Shape make_sphere(const Eigen::Vector3d& centre, double radius) {
  check_radius("make_sphere", radius);
  Shape s;
  s.kind = Shape::Kind::Sphere;
  s.object_T_shape = Pose(centre, Eigen::Quaterniond::Identity());
  s.size = Eigen::Vector3d(radius, 0.0, 0.0);
  return s;
}

Shape make_frustum(double r0, double z0, double r1, double z1, int sides) {
  if (!(z1 > z0)) throw std::invalid_argument("make_frustum: z1 must exceed z0");
  if (r0 < 0 || r1 < 0 || (r0 == 0 && r1 == 0)) throw std::invalid_argument("make_frustum: radii must be >= 0, not both 0");
  if (sides < 3) throw std::invalid_argument("make_frustum: sides must be >= 3");
  Shape s;
  s.kind = Shape::Kind::Convex;
  const double zc = 0.5 * (z0 + z1);
  s.object_T_shape = Pose(Eigen::Vector3d(0, 0, zc), Eigen::Quaterniond::Identity());
  const double k = 1.0 / std::cos(kPi / sides);  // faces tangent to the round frustum
  auto ring = [&](double r, double z) {
    std::vector<int> idx;
    if (r == 0) {
      idx.assign(sides, static_cast<int>(s.convex_points.size()));
      s.convex_points.emplace_back(0, 0, z - zc);
      return idx;
    }
    for (int i = 0; i < sides; ++i) {
      const double a = 2.0 * kPi * i / sides;
      idx.push_back(static_cast<int>(s.convex_points.size()));
      s.convex_points.emplace_back(k * r * std::cos(a), k * r * std::sin(a), z - zc);
    }
    return idx;
  };
  const std::vector<int> b = ring(r0, z0), t = ring(r1, z1);
  if (r0 > 0)
    for (int i = 1; i + 1 < sides; ++i) s.convex_faces.emplace_back(b[0], b[i + 1], b[i]);
  if (r1 > 0)
    for (int i = 1; i + 1 < sides; ++i) s.convex_faces.emplace_back(t[0], t[i], t[i + 1]);
  for (int i = 0; i < sides; ++i) {
    const int j = (i + 1) % sides;
    if (r0 > 0) s.convex_faces.emplace_back(b[i], b[j], t[j]);
    if (r1 > 0) s.convex_faces.emplace_back(b[i], t[j], t[i]);
  }
  return s;
}

double signed_distance(const Shape& shape, const Eigen::Vector3d& p_object) {
  const Eigen::Vector3d p = shape.object_T_shape.inverse() * p_object;
  switch (shape.kind) {
    case Shape::Kind::Box: {
      const Eigen::Vector3d q = p.cwiseAbs() - 0.5 * shape.size;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case Shape::Kind::Capsule: {
      const double h = 0.5 * shape.size.y();
      const Eigen::Vector3d c(0, 0, std::clamp(p.z(), -h, h));
      return (p - c).norm() - shape.size.x();
    }
    case Shape::Kind::Cylinder: {
      const Eigen::Vector2d d(p.head<2>().norm() - shape.size.x(), std::abs(p.z()) - 0.5 * shape.size.y());
      return std::min(std::max(d.x(), d.y()), 0.0) + d.cwiseMax(0.0).norm();
    }
    case Shape::Kind::Sphere:
      return p.norm() - shape.size.x();
    case Shape::Kind::Convex: {
      double max_plane = -std::numeric_limits<double>::infinity();
      double min_dist = std::numeric_limits<double>::infinity();
      for (const auto& f : shape.convex_faces) {
        const Eigen::Vector3d& a = shape.convex_points[f[0]];
        const Eigen::Vector3d& b = shape.convex_points[f[1]];
        const Eigen::Vector3d& c = shape.convex_points[f[2]];
        const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
        max_plane = std::max(max_plane, n.dot(p - a));
        min_dist = std::min(min_dist, (p - closest_on_triangle(p, a, b, c)).norm());
      }
      return max_plane <= 0.0 ? max_plane : min_dist;
    }
  }
  return std::numeric_limits<double>::infinity();
}

void shape_bounds(const Shape& shape, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  const Eigen::Matrix3d rot = shape.object_T_shape.rotation.toRotationMatrix();
  const Eigen::Vector3d c = shape.object_T_shape.position;
  switch (shape.kind) {
    case Shape::Kind::Box: {
      const Eigen::Vector3d h = rot.cwiseAbs() * (0.5 * shape.size);
      lo = c - h;
      hi = c + h;
      return;
    }
    case Shape::Kind::Capsule:
    case Shape::Kind::Cylinder: {
      const Eigen::Vector3d axis = rot.col(2);
      const Eigen::Vector3d a = c - 0.5 * shape.size.y() * axis, b = c + 0.5 * shape.size.y() * axis;
      Eigen::Vector3d ext;
      for (int i = 0; i < 3; ++i)
        ext[i] = shape.size.x() * (shape.kind == Shape::Kind::Capsule ? 1.0 : std::sqrt(std::max(0.0, 1.0 - axis[i] * axis[i])));
      lo = a.cwiseMin(b) - ext;
      hi = a.cwiseMax(b) + ext;
      return;
    }
    case Shape::Kind::Sphere:
      lo = c - Eigen::Vector3d::Constant(shape.size.x());
      hi = c + Eigen::Vector3d::Constant(shape.size.x());
      return;
    case Shape::Kind::Convex: {
      lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      hi = -lo;
      for (const auto& q : shape.convex_points) {
        const Eigen::Vector3d w = shape.object_T_shape * q;
        lo = lo.cwiseMin(w);
        hi = hi.cwiseMax(w);
      }
      return;
    }
  }
}

cloud::TriangleMesh shape_mesh(const Shape& shape) {
  cloud::TriangleMesh local;
  switch (shape.kind) {
    case Shape::Kind::Box:
      local = box_mesh(shape.size, 1.0);
      break;
    case Shape::Kind::Capsule:
    case Shape::Kind::Cylinder: {
      const double h = 0.5 * shape.size.y();
      const TubeCap cap = shape.kind == Shape::Kind::Capsule ? TubeCap::Round : TubeCap::Flat;
      local = sweep_tube({Eigen::Vector3d(0, 0, -h), Eigen::Vector3d(0, 0, h)}, shape.size.x(), 16, cap, cap);
      break;
    }
    case Shape::Kind::Sphere: {
      Profile p = arc(Eigen::Vector2d::Zero(), shape.size.x(), -0.5 * kPi, 0.5 * kPi, 8);
      p.front().x() = 0.0;
      p.back().x() = 0.0;
      local = revolve(p, 16);
      break;
    }
    case Shape::Kind::Convex:
      local.vertices = shape.convex_points;
      local.triangles = shape.convex_faces;
      break;
  }
  return transformed(local, shape.object_T_shape);
}

std::vector<Shape> wall_shapes(const Profile& midline, double thickness, double box_width, int min_boxes, int max_boxes) {
  const int n = static_cast<int>(midline.size());
  if (n < 2) throw std::invalid_argument("wall_shapes: midline needs at least 2 points");
  if (!(thickness > 0.0)) throw std::invalid_argument("wall_shapes: thickness must be positive");
  if (!(box_width > 0.0) || min_boxes < 3 || max_boxes < min_boxes) throw std::invalid_argument("wall_shapes: bad box counts");
  const double h = 0.5 * thickness;
  std::vector<Eigen::Vector2d> d(n - 1);
  std::vector<double> len(n - 1);
  for (int k = 0; k + 1 < n; ++k) {
    len[k] = (midline[k + 1] - midline[k]).norm();
    if (len[k] < 1e-9) throw std::invalid_argument("wall_shapes: repeated midline point " + std::to_string(k));
    d[k] = (midline[k + 1] - midline[k]) / len[k];
  }
  // tan(θ/2) of the turn at interior midline point i (0 at the ends).
  auto half_turn_tan = [&](int i) {
    if (i <= 0 || i >= n - 1) return 0.0;
    const double c = std::clamp(d[i - 1].dot(d[i]), -1.0, 1.0);
    const double theta = std::acos(c);
    return std::tan(0.5 * theta);
  };
  std::vector<Shape> out;
  for (int k = 0; k + 1 < n; ++k) {
    const Eigen::Vector2d& a = midline[k];
    const Eigen::Vector2d& b = midline[k + 1];
    const bool from_axis = a.x() < 1e-12, to_axis = b.x() < 1e-12;
    if (from_axis || to_axis) {
      if (std::abs(d[k].y()) > 1e-9)
        throw std::invalid_argument("wall_shapes: a midline segment touching the axis must be horizontal (segment " + std::to_string(k) + ")");
      const double r = (from_axis ? b.x() : a.x()) + h * half_turn_tan(from_axis ? k + 1 : k);
      out.push_back(make_cylinder(Eigen::Vector3d(0, 0, a.y() - h), Eigen::Vector3d(0, 0, a.y() + h), r));
      continue;
    }
    const bool after_disc = k > 0 && midline[k - 1].x() < 1e-12;
    const double ext0 = after_disc ? 0.0 : h * half_turn_tan(k);
    const double ext1 = (k + 1 == n - 1) ? h : h * half_turn_tan(k + 1);
    const double r_max = std::max(a.x(), b.x()) + h;
    const int boxes = std::clamp(static_cast<int>(std::lround(2.0 * kPi * r_max / box_width)), min_boxes, max_boxes);
    const double width = 2.0 * r_max * std::tan(kPi / boxes) * 1.02;
    const double length = len[k] + ext0 + ext1;
    const Eigen::Vector2d mid = a + (0.5 * (len[k] + ext1 - ext0)) * d[k];
    for (int i = 0; i < boxes; ++i) {
      const double phi = 2.0 * kPi * (i + 0.5) / boxes;
      const double c = std::cos(phi), s = std::sin(phi);
      Eigen::Matrix3d rot;
      rot.col(0) = Eigen::Vector3d(-s, c, 0);                              // tangential
      rot.col(1) = Eigen::Vector3d(d[k].x() * c, d[k].x() * s, d[k].y());  // along the profile
      rot.col(2) = rot.col(0).cross(rot.col(1));                           // wall normal
      const Pose pose(Eigen::Vector3d(mid.x() * c, mid.x() * s, mid.y()), Eigen::Quaterniond(rot).normalized());
      out.push_back(make_box(pose, Eigen::Vector3d(width, length, thickness)));
    }
  }
  return out;
}

int wall_max_boxes(double box_width) {
  if (!(box_width > 0.0)) throw std::invalid_argument("wall_max_boxes: box_width must be positive");
  return std::max(12, static_cast<int>(std::lround(32 * 0.03 / box_width)));
}

void check_wall_box_width(double w, const std::string& who) {
  if (!(w >= kMinWallBoxWidth && w <= kMaxWallBoxWidth))
    throw std::invalid_argument(who + ": wall_box_width must be in [" + std::to_string(kMinWallBoxWidth) + ", " +
                                std::to_string(kMaxWallBoxWidth) + "] m, got " + std::to_string(w));
}

std::vector<Shape> revolved_solid_shapes(const Profile& outer, int sides) {
  std::vector<Shape> out;
  for (std::size_t k = 0; k + 1 < outer.size(); ++k) {
    const Eigen::Vector2d& a = outer[k];
    const Eigen::Vector2d& b = outer[k + 1];
    if (b.y() < a.y() - 1e-12) throw std::invalid_argument("revolved_solid_shapes: the outer curve must rise monotonically");
    if (b.y() - a.y() < 1e-9) continue;  // horizontal: a flat face of the neighbouring pieces
    if (std::abs(a.x() - b.x()) < 1e-9) {
      out.push_back(make_cylinder(Eigen::Vector3d(0, 0, a.y()), Eigen::Vector3d(0, 0, b.y()), a.x()));
    } else {
      out.push_back(make_frustum(a.x(), a.y(), b.x(), b.y(), sides));
    }
  }
  return out;
}

std::vector<Shape> tube_shapes(const Polyline& path, double radius, bool start_buried, bool end_buried) {
  if (path.size() < 2) throw std::invalid_argument("tube_shapes: path needs at least 2 points");
  std::vector<Shape> out;
  const std::size_t last = path.size() - 2;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const bool buried = (k == 0 && start_buried) || (k == last && end_buried);
    out.push_back(buried ? make_cylinder(path[k], path[k + 1], radius) : make_capsule(path[k], path[k + 1], radius));
  }
  return out;
}

}  // namespace basin::objects

#include "basin/hand/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "basin/core/io.hpp"

namespace basin::hand {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Depth of a point inside a shape (shape frame): > 0 inside, ≤ 0 outside (not a distance
/// outside, only its sign matters there).
inline double inside_depth(const Shape& shape, const Eigen::Vector3d& p) {
  switch (shape.type) {
    case ShapeType::kBox:
      return (shape.half_extents - p.cwiseAbs()).minCoeff();
    case ShapeType::kSphere:
      return shape.radius - p.norm();
    case ShapeType::kCylinder:
      return std::min(shape.radius - std::hypot(p.x(), p.y()), shape.half_length - std::abs(p.z()));
  }
  return -kInf;
}

/// Half extents of the shape's bounding box in its own frame. Its inside_depth is at least
/// the shape's at every point (a sphere or cylinder lies inside it), and its smallest half
/// extent is the largest depth any point can have in the shape.
inline Eigen::Vector3d bounding_half_extents(const Shape& shape) {
  switch (shape.type) {
    case ShapeType::kBox:
      return shape.half_extents;
    case ShapeType::kSphere:
      return Eigen::Vector3d::Constant(shape.radius);
    case ShapeType::kCylinder:
      return Eigen::Vector3d(shape.radius, shape.radius, shape.half_length);
  }
  return Eigen::Vector3d::Constant(kInf);
}

/// Narrows the cell offsets [k0, k1] of a column (centres first + k·step·ẑ in the world;
/// `local` = that first centre and `dz` = the step, both in the shape's frame) to those
/// whose centre c satisfies |c_i| ≤ bound_i for every axis i. Conservative by a margin of
/// 1e-9 cells. False if none does.
inline bool narrow_to_box(const Eigen::Vector3d& local, const Eigen::Vector3d& dz, const Eigen::Vector3d& bound,
                          int& k0, int& k1) {
  double t0 = k0, t1 = k1;
  for (int i = 0; i < 3; ++i) {
    if (!(bound[i] >= 0.0)) return false;
    if (std::abs(dz[i]) < 1e-300) {
      if (std::abs(local[i]) > bound[i]) return false;
      continue;
    }
    double a = (-bound[i] - local[i]) / dz[i], b = (bound[i] - local[i]) / dz[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (!(t0 <= t1 + 2e-9)) return false;
  k0 = std::max(k0, static_cast<int>(std::ceil(t0 - 1e-9)));
  k1 = std::min(k1, static_cast<int>(std::floor(t1 + 1e-9)));
  return k0 <= k1;
}

void ensure_geometry(const HandModel& model, HandData& data) {
  if (!data.geometry_current) update_geometry(model, data);
}

/// Shapes of the selected links (all when `links` is empty), as indices into data.shapes.
std::vector<int> selected_shapes(const HandModel& model, const HandData& data,
                                 const std::vector<int>& links) {
  std::vector<int> out;
  if (links.empty()) {
    for (int s = 0; s < static_cast<int>(data.shapes.size()); ++s) out.push_back(s);
    return out;
  }
  for (int l : links) {
    if (l < 0 || l >= model.num_links())
      throw std::invalid_argument("link index " + std::to_string(l) + " is out of range");
    for (int s = data.shape_begin[static_cast<std::size_t>(l)];
         s < data.shape_begin[static_cast<std::size_t>(l) + 1]; ++s)
      out.push_back(s);
  }
  return out;
}

inline bool in_box(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y() &&
         p.z() >= lo.z() && p.z() <= hi.z();
}

}  // namespace

SurfacePoint closest_point_on_shape(const Shape& shape, const Eigen::Vector3d& p) {
  SurfacePoint out;
  switch (shape.type) {
    case ShapeType::kBox: {
      const Eigen::Vector3d& h = shape.half_extents;
      const Eigen::Vector3d d = p.cwiseAbs() - h;
      int axis = 0;
      const double dmax = d.maxCoeff(&axis);
      if (dmax > 0.0) {  // outside: clamp onto the box
        out.point = p.cwiseMax(-h).cwiseMin(h);
        const Eigen::Vector3d diff = p - out.point;
        out.signed_distance = diff.norm();
        out.normal = diff / out.signed_distance;
      } else {  // inside or on the surface: the nearest face
        out.point = p;
        const double sign = p[axis] >= 0.0 ? 1.0 : -1.0;
        out.point[axis] = sign * h[axis];
        out.normal = Eigen::Vector3d::Unit(axis) * sign;
        out.signed_distance = dmax;
      }
      break;
    }
    case ShapeType::kSphere: {
      const double n = p.norm();
      const Eigen::Vector3d dir = n > 0.0 ? Eigen::Vector3d(p / n) : Eigen::Vector3d::UnitZ();
      out.point = shape.radius * dir;
      out.normal = dir;
      out.signed_distance = n - shape.radius;
      break;
    }
    case ShapeType::kCylinder: {
      const double r = shape.radius, h = shape.half_length;
      const double rho = std::hypot(p.x(), p.y());
      const Eigen::Vector3d u =
          rho > 0.0 ? Eigen::Vector3d(p.x() / rho, p.y() / rho, 0.0) : Eigen::Vector3d::UnitX();
      const double dr = rho - r;
      const double dz = std::abs(p.z()) - h;
      const double sz = p.z() >= 0.0 ? 1.0 : -1.0;
      if (dr > 0.0 || dz > 0.0) {  // outside
        out.point = std::min(rho, r) * u;
        out.point.z() = std::clamp(p.z(), -h, h);
        const Eigen::Vector3d diff = p - out.point;
        out.signed_distance = diff.norm();
        out.normal = diff / out.signed_distance;
      } else if (dr >= dz) {  // inside, nearer the side wall
        out.point = r * u;
        out.point.z() = p.z();
        out.normal = u;
        out.signed_distance = dr;
      } else {  // inside, nearer a cap
        out.point = Eigen::Vector3d(p.x(), p.y(), sz * h);
        out.normal = Eigen::Vector3d(0.0, 0.0, sz);
        out.signed_distance = dz;
      }
      break;
    }
  }
  return out;
}

namespace {

void check_link_geometry(const HandModel& model, int link) {
  if (link < 0 || link >= model.num_links())
    throw std::invalid_argument("link index " + std::to_string(link) + " is out of range");
  if (model.link(link).shapes.empty())
    throw std::invalid_argument("link [" + model.link(link).name + "] has no collision geometry");
}

// Eq. 14's a_ij: the point of link L_i's surface closest to p_j (link checked, geometry current).
SurfacePoint closest_on_link(const HandModel& model, const HandData& data, int link,
                             const Eigen::Vector3d& world_p) {
  const int first = data.shape_begin[static_cast<std::size_t>(link)];
  const int last = data.shape_begin[static_cast<std::size_t>(link) + 1];
  SurfacePoint best;
  for (int s = first; s < last; ++s) {
    const PosedShape& posed = data.shapes[static_cast<std::size_t>(s)];
    const Shape& shape = model.link(link).shapes[static_cast<std::size_t>(posed.shape)];
    const SurfacePoint sp =
        closest_point_on_shape(shape, posed.shape_R_world * (world_p - posed.world_p_shape));
    if (s == first || sp.signed_distance < best.signed_distance) {
      best.signed_distance = sp.signed_distance;
      best.point = posed.world_R_shape * sp.point + posed.world_p_shape;
      best.normal = posed.world_R_shape * sp.normal;
    }
  }
  return best;
}

}  // namespace

SurfacePoint closest_point_on_link(const HandModel& model, HandData& data, int link,
                                   const Eigen::Vector3d& world_p) {
  check_link_geometry(model, link);
  ensure_geometry(model, data);
  return closest_on_link(model, data, link, world_p);
}

void closest_points_on_link(const HandModel& model, HandData& data, int link,
                            const std::vector<Eigen::Vector3d>& world_points,
                            std::vector<SurfacePoint>& out) {
  check_link_geometry(model, link);
  ensure_geometry(model, data);
  out.resize(world_points.size());
  for (std::size_t i = 0; i < world_points.size(); ++i)
    out[i] = closest_on_link(model, data, link, world_points[i]);
}

double signed_distance_to_hand(const HandModel& model, HandData& data,
                               const Eigen::Vector3d& world_p, int* nearest_link) {
  ensure_geometry(model, data);
  double best = kInf;
  int best_link = -1;
  for (const PosedShape& posed : data.shapes) {
    const Shape& shape = model.link(posed.link).shapes[static_cast<std::size_t>(posed.shape)];
    const Eigen::Vector3d local = posed.shape_R_world * (world_p - posed.world_p_shape);
    const double d = closest_point_on_shape(shape, local).signed_distance;
    if (d < best) {
      best = d;
      best_link = posed.link;
    }
  }
  if (nearest_link) *nearest_link = best_link;
  return best;
}

// --- PointGrid --------------------------------------------------------------------------

PointGrid::PointGrid(const std::vector<Eigen::Vector3d>& points, double cell_size)
    : cell_(cell_size) {
  if (!std::isfinite(cell_size) || !(cell_size > 0.0))
    throw std::invalid_argument("PointGrid: cell size " + std::to_string(cell_size) +
                                " must be positive and finite");
  if (points.empty()) {
    cell_start_.assign(1, 0);
    return;
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite())
      throw std::invalid_argument("PointGrid: point " + std::to_string(i) + " is not finite");
    lo = lo.cwiseMin(points[i]);
    hi = hi.cwiseMax(points[i]);
  }
  origin_ = lo;
  const auto dims_for = [&](double cell) {
    return Eigen::Vector3d(((hi - lo) / cell).array().floor() + 1.0);
  };
  while (dims_for(cell_).prod() > double(1 << 22)) cell_ *= 2.0;
  dims_ = dims_for(cell_).cast<int>();
  const std::size_t cells = static_cast<std::size_t>(dims_.prod());
  std::vector<int> cell_of(points.size());
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3i c =
        (((points[i] - origin_) / cell_).array().floor().cast<int>()).min(dims_.array() - 1).max(0);
    cell_of[i] = (c.x() * dims_.y() + c.y()) * dims_.z() + c.z();
    ++cell_start_[static_cast<std::size_t>(cell_of[i]) + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  points_.resize(points.size());
  index_.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int k = fill[static_cast<std::size_t>(cell_of[i])]++;
    points_[static_cast<std::size_t>(k)] = points[i];
    index_[static_cast<std::size_t>(k)] = static_cast<int>(i);
  }
}

bool PointGrid::overlaps(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
  Eigen::Vector3i c0, c1;
  return cell_range(lo, hi, c0, c1);
}

bool PointGrid::cell_range(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                           Eigen::Vector3i& c0, Eigen::Vector3i& c1) const {
  if (points_.empty()) return false;
  const Eigen::Vector3d a = (lo - origin_) / cell_;
  const Eigen::Vector3d b = (hi - origin_) / cell_;
  for (int i = 0; i < 3; ++i) {
    if (!(b[i] >= 0.0) || !(a[i] < dims_[i])) return false;  // disjoint (or NaN)
    c0[i] = std::max(0, static_cast<int>(std::floor(a[i])));
    c1[i] = std::min(dims_[i] - 1, static_cast<int>(std::floor(b[i])));
  }
  return true;
}

// --- penetration ------------------------------------------------------------------------

Penetration max_penetration(const HandModel& model, HandData& data,
                            const std::vector<Eigen::Vector3d>& world_points,
                            const std::vector<int>& links) {
  ensure_geometry(model, data);
  const std::vector<int> shapes = selected_shapes(model, data, links);
  Penetration best;
  for (std::size_t i = 0; i < world_points.size(); ++i) {
    const Eigen::Vector3d& p = world_points[i];
    if (!in_box(p, data.aabb_min, data.aabb_max)) continue;
    for (int s : shapes) {
      const PosedShape& posed = data.shapes[static_cast<std::size_t>(s)];
      if (!in_box(p, posed.aabb_min, posed.aabb_max)) continue;
      const Shape& shape = model.link(posed.link).shapes[static_cast<std::size_t>(posed.shape)];
      const double depth = inside_depth(shape, posed.shape_R_world * (p - posed.world_p_shape));
      if (depth > best.depth) {
        best.depth = depth;
        best.point = static_cast<int>(i);
        best.link = posed.link;
      }
    }
  }
  return best;
}

Penetration max_penetration(const HandModel& model, HandData& data, const PointGrid& grid,
                            const std::vector<int>& links) {
  ensure_geometry(model, data);
  Penetration best;
  if (!grid.overlaps(data.aabb_min, data.aabb_max)) return best;
  // inside_depth is 1-Lipschitz in the point and bounded by that of the shape's bounding
  // box, so a cell whose centre c has box depth δ(c) holds no point deeper than δ(c) + reach:
  // only cells with |c_i| ≤ h_i + reach − best are visited (and none when the smallest h_i
  // cannot beat the deepest point so far), one interval of cells per grid column. Ties (for
  // the lower point index) are still visited.
  const double reach = grid.cell_reach();
  auto visit = [&](int s) {
    const PosedShape& posed = data.shapes[static_cast<std::size_t>(s)];
    const Shape& shape = model.link(posed.link).shapes[static_cast<std::size_t>(posed.shape)];
    const Eigen::Vector3d half = bounding_half_extents(shape);
    if (half.minCoeff() < best.depth || !(half.minCoeff() > 0.0)) return;
    const Eigen::Vector3d dz = posed.shape_R_world.col(2);  // world +z in the shape's frame
    auto narrow = [&](const Eigen::Vector3d& first, double step, int& k0, int& k1) {
      const Eigen::Vector3d bound = half.array() + (reach - best.depth);
      return narrow_to_box(posed.shape_R_world * (first - posed.world_p_shape), step * dz, bound, k0, k1);
    };
    grid.for_each_run_near(posed.aabb_min, posed.aabb_max, narrow,
                           [&](const Eigen::Vector3d* points, const int* index, int count) {
      for (int k = 0; k < count; ++k) {
        const Eigen::Vector3d& p = points[k];
        if (!in_box(p, posed.aabb_min, posed.aabb_max)) continue;
        const double depth = inside_depth(shape, posed.shape_R_world * (p - posed.world_p_shape));
        // ties broken by the lower point index, as in the brute-force loop's visiting order
        if (depth > best.depth || (depth == best.depth && depth > 0.0 && index[k] < best.point)) {
          best.depth = depth;
          best.point = index[k];
          best.link = posed.link;
        }
      }
    });
  };
  if (links.empty()) {
    for (int s = 0; s < static_cast<int>(data.shapes.size()); ++s) visit(s);
  } else {
    for (int s : selected_shapes(model, data, links)) visit(s);
  }
  return best;
}

// --- export -----------------------------------------------------------------------------

namespace {

/// A shape's polyhedron in its own frame: vertices and triangles (any winding).
struct ShapeMesh {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> t;
};

/// A box: its 8 corners, two triangles per face.
void box_polyhedron(const Shape& shape, ShapeMesh& m) {
  const Eigen::Vector3d& h = shape.half_extents;
  for (int i = 0; i < 8; ++i)
    m.v.emplace_back((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(), (i & 4 ? 1 : -1) * h.z());
  const int faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& f : faces) {
    m.t.emplace_back(f[0], f[1], f[2]);
    m.t.emplace_back(f[0], f[2], f[3]);
  }
}

/// A cylinder along z: `segments` vertex pairs (bottom, top) around, the two caps' centres
/// last; a quad per side and a fan on each cap.
void cylinder_polyhedron(const Shape& shape, int segments, ShapeMesh& m) {
  const int n = segments;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    m.v.emplace_back(shape.radius * std::cos(a), shape.radius * std::sin(a), -shape.half_length);
    m.v.emplace_back(shape.radius * std::cos(a), shape.radius * std::sin(a), shape.half_length);
  }
  m.v.emplace_back(0.0, 0.0, -shape.half_length);
  m.v.emplace_back(0.0, 0.0, shape.half_length);
  const int bottom = 2 * n, top = 2 * n + 1;
  for (int i = 0; i < n; ++i) {
    const int a0 = 2 * i, a1 = 2 * i + 1, b0 = 2 * ((i + 1) % n), b1 = b0 + 1;
    m.t.emplace_back(a0, b0, b1);
    m.t.emplace_back(a0, b1, a1);
    m.t.emplace_back(bottom, b0, a0);
    m.t.emplace_back(top, a1, b1);
  }
}

/// A sphere: the bottom pole, rings of `segments` vertices at max(2, segments / 2) − 1
/// polar angles, the top pole; fans at the poles and quads between the rings.
void sphere_polyhedron(const Shape& shape, int segments, ShapeMesh& m) {
  const int n = segments, rings = std::max(2, segments / 2);
  m.v.emplace_back(0.0, 0.0, -shape.radius);
  for (int r = 1; r < rings; ++r) {
    const double polar = M_PI * r / rings;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * M_PI * i / n;
      m.v.emplace_back(shape.radius * std::sin(polar) * std::cos(a),
                       shape.radius * std::sin(polar) * std::sin(a),
                       -shape.radius * std::cos(polar));
    }
  }
  m.v.emplace_back(0.0, 0.0, shape.radius);
  const auto ring = [&](int r, int i) { return 1 + (r - 1) * n + (i % n); };
  const int top = static_cast<int>(m.v.size()) - 1;
  for (int i = 0; i < n; ++i) {
    m.t.emplace_back(0, ring(1, i + 1), ring(1, i));
    m.t.emplace_back(top, ring(rings - 1, i), ring(rings - 1, i + 1));
    for (int r = 1; r + 1 < rings; ++r) {
      m.t.emplace_back(ring(r, i), ring(r, i + 1), ring(r + 1, i + 1));
      m.t.emplace_back(ring(r, i), ring(r + 1, i + 1), ring(r + 1, i));
    }
  }
}

/// Every triangle oriented outwards (the shapes are convex about their centre).
void orient_outwards(ShapeMesh& m) {
  for (Eigen::Vector3i& tri : m.t) {
    const Eigen::Vector3d& a = m.v[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d& b = m.v[static_cast<std::size_t>(tri[1])];
    const Eigen::Vector3d& c = m.v[static_cast<std::size_t>(tri[2])];
    if ((b - a).cross(c - a).dot(a + b + c) < 0.0) std::swap(tri[1], tri[2]);
  }
}

}  // namespace

HandMesh collision_mesh(const HandModel& model, HandData& data, int segments) {
  if (segments < 3)
    throw std::invalid_argument("collision_mesh: segments = " + std::to_string(segments) + " < 3");
  ensure_geometry(model, data);
  HandMesh mesh;
  for (const PosedShape& posed : data.shapes) {
    const Shape& shape = model.link(posed.link).shapes[static_cast<std::size_t>(posed.shape)];
    ShapeMesh m;
    switch (shape.type) {
      case ShapeType::kBox:
        box_polyhedron(shape, m);
        break;
      case ShapeType::kCylinder:
        cylinder_polyhedron(shape, segments, m);
        break;
      case ShapeType::kSphere:
        sphere_polyhedron(shape, segments, m);
        break;
    }
    orient_outwards(m);
    // Posed in the world and appended, each triangle tagged with its link.
    const int base = static_cast<int>(mesh.vertices.size());
    for (const Eigen::Vector3d& p : m.v)
      mesh.vertices.push_back(posed.world_R_shape * p + posed.world_p_shape);
    for (const Eigen::Vector3i& tri : m.t) {
      mesh.triangles.push_back(tri + Eigen::Vector3i::Constant(base));
      mesh.triangle_link.push_back(posed.link);
    }
  }
  return mesh;
}

void save_ply(const std::string& path, const HandMesh& mesh) {
  write_file_atomic(path, [&](std::ostream& out) {
    out << "ply\nformat ascii 1.0\ncomment basin hand collision geometry (metres)\n";
    out << "element vertex " << mesh.vertices.size() << "\n";
    out << "property float x\nproperty float y\nproperty float z\n";
    out << "element face " << mesh.triangles.size() << "\n";
    out << "property list uchar int vertex_indices\nend_header\n";
    char line[128];
    for (const Eigen::Vector3d& p : mesh.vertices) {
      std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", p.x(), p.y(), p.z());
      out << line;
    }
    for (const Eigen::Vector3i& t : mesh.triangles)
      out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  });
}

}  // namespace basin::hand

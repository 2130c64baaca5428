// The virtual depth camera: rays cast against a bounding-volume hierarchy of the mesh.
#include "basin/cloud/sensor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "basin/cloud/io_detail.h"

namespace basin::cloud {
namespace {

constexpr double kPi = 3.14159265358979323846;

void check_mesh(const TriangleMesh& mesh, const char* who) {
  if (mesh.triangles.empty()) throw std::invalid_argument(std::string(who) + ": the mesh has no triangles");
  const int n = static_cast<int>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (mesh.triangles[t].minCoeff() < 0 || mesh.triangles[t].maxCoeff() >= n)
      throw std::invalid_argument(std::string(who) + ": triangle " + std::to_string(t) + " has an index out of range (" +
                                  std::to_string(n) + " vertices)");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      throw std::invalid_argument(std::string(who) + ": vertex " + std::to_string(i) + " is not finite");
}

/// Closest-hit ray queries against one mesh: a bounding-volume hierarchy (axis-aligned
/// boxes, median split on the longest axis of the centroids, ≤ 4 triangles a leaf) and
/// Möller–Trumbore intersection, both in double precision, both faces of every triangle.
/// Immutable after construction: cast() is const and thread-safe.
class RayCaster {
 public:
  explicit RayCaster(const TriangleMesh& mesh) {
    const std::size_t n = mesh.triangles.size();
    triangles_.reserve(n);
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const Eigen::Vector3d& a = mesh.vertices[t[0]];
      triangles_.push_back({a, mesh.vertices[t[1]] - a, mesh.vertices[t[2]] - a});
    }
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) order_[i] = static_cast<int>(i);
    std::vector<Eigen::Vector3d> centroids(n);
    for (std::size_t i = 0; i < n; ++i)
      centroids[i] = triangles_[i].a + (triangles_[i].e1 + triangles_[i].e2) / 3.0;
    nodes_.reserve(2 * n / kLeafSize + 2);
    if (n > 0) build(0, static_cast<int>(n), centroids);
    // Store triangles in leaf order, so that a leaf reads contiguous memory.
    std::vector<Triangle> sorted(n);
    for (std::size_t i = 0; i < n; ++i) sorted[i] = triangles_[order_[i]];
    triangles_.swap(sorted);
  }

  /// Range of the closest hit within [0, length], or −1.
  double cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double length) const {
    return traverse(origin, direction, length, /*any_hit=*/false);
  }
  /// Whether any hit lies within [0, length) (an occlusion test; stops at the first hit).
  bool blocked(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double length) const {
    return traverse(origin, direction, length, /*any_hit=*/true) >= 0.0;
  }

 private:
  double traverse(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double length, bool any_hit) const {
    if (nodes_.empty()) return -1.0;
    Eigen::Vector3d inverse;
    for (int k = 0; k < 3; ++k)
      inverse[k] = std::abs(direction[k]) > 1e-300 ? 1.0 / direction[k] : (direction[k] < 0 ? -1e300 : 1e300);
    double best = length;
    bool hit = false;
    int stack[64];  // the median split bounds the depth by log2(triangles) + 1
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const int index = stack[--top];
      const Node& node = nodes_[index];
      if (!box_hit(node, origin, inverse, best)) continue;
      if (node.count > 0) {
        for (int i = node.first; i < node.first + node.count; ++i) {
          const double t = triangle_hit(triangles_[i], origin, direction);
          if (t >= 0.0 && (any_hit ? t < best : t <= best)) {
            best = t;
            hit = true;
            if (any_hit) return best;
          }
        }
        continue;
      }
      // Children: left = index + 1, right = node.first. The nearer one is pushed last.
      const bool left_near = direction[node.axis] >= 0.0;
      stack[top++] = left_near ? node.first : index + 1;
      stack[top++] = left_near ? index + 1 : node.first;
    }
    return hit ? best : -1.0;
  }

  static constexpr int kLeafSize = 4;
  struct Triangle {
    Eigen::Vector3d a, e1, e2;
  };
  struct Node {
    Eigen::Vector3d lo, hi;
    int first = 0;  // leaf: first triangle; inner: index of the right child (left is next)
    int count = 0;  // triangles in a leaf, 0 for an inner node
    int axis = 0;   // split axis of an inner node
  };

  int build(int begin, int end, const std::vector<Eigen::Vector3d>& centroids) {
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
    Eigen::Vector3d clo = lo, chi = hi;
    for (int i = begin; i < end; ++i) {
      const Triangle& t = triangles_[order_[i]];
      for (const Eigen::Vector3d& v : {t.a, Eigen::Vector3d(t.a + t.e1), Eigen::Vector3d(t.a + t.e2)}) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      clo = clo.cwiseMin(centroids[order_[i]]);
      chi = chi.cwiseMax(centroids[order_[i]]);
    }
    nodes_[index].lo = lo;
    nodes_[index].hi = hi;
    if (end - begin <= kLeafSize) {
      nodes_[index].first = begin;
      nodes_[index].count = end - begin;
      return index;
    }
    Eigen::Index axis = 0;
    (chi - clo).maxCoeff(&axis);
    const int middle = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end, [&](int x, int y) {
      const double cx = centroids[x][axis], cy = centroids[y][axis];
      return cx < cy || (cx == cy && x < y);  // a strict total order: the tree is deterministic
    });
    build(begin, middle, centroids);  // the left child is index + 1
    const int right = build(middle, end, centroids);
    nodes_[index].first = right;
    nodes_[index].axis = static_cast<int>(axis);
    return index;
  }

  static bool box_hit(const Node& node, const Eigen::Vector3d& origin, const Eigen::Vector3d& inverse, double best) {
    double near = 0.0, far = best;
    for (int k = 0; k < 3; ++k) {
      double t0 = (node.lo[k] - origin[k]) * inverse[k], t1 = (node.hi[k] - origin[k]) * inverse[k];
      if (t0 > t1) std::swap(t0, t1);
      near = std::max(near, t0);
      far = std::min(far, t1 * (1.0 + 1e-12) + 1e-15);  // keep hits that graze a box face
      if (near > far) return false;
    }
    return true;
  }

  static double triangle_hit(const Triangle& tri, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
    constexpr double kEdge = 1e-10;  // barycentric slack: a ray through a shared edge hits both
    const Eigen::Vector3d p = direction.cross(tri.e2);
    const double det = tri.e1.dot(p);
    if (std::abs(det) < 1e-300) return -1.0;
    const double inv_det = 1.0 / det;
    const Eigen::Vector3d s = origin - tri.a;
    const double u = s.dot(p) * inv_det;
    if (u < -kEdge || u > 1.0 + kEdge) return -1.0;
    const Eigen::Vector3d q = s.cross(tri.e1);
    const double v = direction.dot(q) * inv_det;
    if (v < -kEdge || u + v > 1.0 + kEdge) return -1.0;
    return tri.e2.dot(q) * inv_det;
  }

  std::vector<Triangle> triangles_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

/// The pinhole model of CameraParams (see sensor.hpp).
struct Pinhole {
  explicit Pinhole(const CameraParams& camera) {
    position = camera.position();
    forward = (camera.target - position).normalized();
    const double azimuth = camera.azimuth_deg * kPi / 180.0;
    right = Eigen::Vector3d(-std::sin(azimuth), std::cos(azimuth), 0.0);
    up = right.cross(forward);
    focal = 0.5 * camera.height / std::tan(0.5 * camera.fov_y_deg * kPi / 180.0);
    half_width = 0.5 * camera.width;
    half_height = 0.5 * camera.height;
  }
  Eigen::Vector3d pixel_ray(int column, int row) const {
    const double x = (column + 0.5 - half_width) / focal;
    const double y = (row + 0.5 - half_height) / focal;
    return (forward + x * right - y * up).normalized();
  }
  Eigen::Vector3d position, forward, right, up;
  double focal = 1.0, half_width = 0.5, half_height = 0.5;
};

double triangle_area(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  return 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm();
}

double coverage(const TriangleMesh& mesh, const CameraParams& camera, const Pinhole& pinhole, const RayCaster& caster,
                int samples) {
  double total = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) total += triangle_area(mesh, t);
  if (!(total > 0.0)) return 0.0;
  // R2 low-discrepancy sequence (Roberts 2018): the plastic number's reciprocal powers.
  const double g = 1.32471795724474602596;
  const double a1 = 1.0 / g, a2 = 1.0 / (g * g);
  const double tan_x = pinhole.half_width / pinhole.focal, tan_y = pinhole.half_height / pinhole.focal;
  double seen_area = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const double area = triangle_area(mesh, t);
    if (!(area > 0.0)) continue;
    const int n = std::max(1, static_cast<int>(std::lround(samples * area / total)));
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d ab = mesh.vertices[t[1]] - a, ac = mesh.vertices[t[2]] - a;
    int seen = 0;
    for (int i = 0; i < n; ++i) {
      double u = std::fmod(0.5 + a1 * (i + 1), 1.0), v = std::fmod(0.5 + a2 * (i + 1), 1.0);
      if (u + v > 1.0) {
        u = 1.0 - u;
        v = 1.0 - v;
      }
      const Eigen::Vector3d s = a + u * ab + v * ac;
      const Eigen::Vector3d to_s = s - pinhole.position;
      const double range = to_s.norm();
      const double z = to_s.dot(pinhole.forward);
      if (!(z > 0.0) || range > camera.max_range_m) continue;
      if (std::abs(to_s.dot(pinhole.right)) > tan_x * z || std::abs(to_s.dot(pinhole.up)) > tan_y * z) continue;
      const double tolerance = std::max(1e-6, 1e-6 * range);
      if (!caster.blocked(pinhole.position, to_s / range, range - tolerance)) ++seen;
    }
    seen_area += area * seen / n;
  }
  return std::clamp(seen_area / total, 0.0, 1.0);
}

}  // namespace

void CameraParams::validate() const {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("CameraParams: " + what); };
  if (width < 1 || width > 16384) fail("width must be in [1, 16384], got " + std::to_string(width));
  if (height < 1 || height > 16384) fail("height must be in [1, 16384], got " + std::to_string(height));
  if (!(fov_y_deg > 0.0 && fov_y_deg < 180.0)) fail("fov_y_deg must be in (0, 180), got " + detail::format_double(fov_y_deg));
  if (!std::isfinite(azimuth_deg)) fail("azimuth_deg must be finite");
  if (!(elevation_deg >= -90.0 && elevation_deg <= 90.0))
    fail("elevation_deg must be in [-90, 90], got " + detail::format_double(elevation_deg));
  if (!(distance_m > 0.0 && std::isfinite(distance_m))) fail("distance_m must be positive, got " + detail::format_double(distance_m));
  if (!target.allFinite()) fail("target must be finite");
  if (!(noise_m >= 0.0 && std::isfinite(noise_m))) fail("noise_m must be >= 0, got " + detail::format_double(noise_m));
  if (!(max_range_m > 0.0 && std::isfinite(max_range_m)))
    fail("max_range_m must be positive, got " + detail::format_double(max_range_m));
}

Eigen::Vector3d CameraParams::position() const {
  const double a = azimuth_deg * kPi / 180.0, e = elevation_deg * kPi / 180.0;
  return target + distance_m * Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
}

SensedCloud sense(const TriangleMesh& world_mesh, const CameraParams& camera, Rng& rng) {
  camera.validate();
  check_mesh(world_mesh, "sense");
  const Pinhole pinhole(camera);
  const RayCaster caster(world_mesh);

  // Only pixels inside the projection of the mesh's bounding box can see it.
  int column_lo = 0, column_hi = camera.width - 1, row_lo = 0, row_hi = camera.height - 1;
  {
    const Eigen::Vector3d lo = world_mesh.min_corner(), hi = world_mesh.max_corner();
    bool all_in_front = true;
    double x_min = 1e300, x_max = -1e300, y_min = 1e300, y_max = -1e300;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
      const Eigen::Vector3d d = corner - pinhole.position;
      const double z = d.dot(pinhole.forward);
      if (!(z > 1e-9)) {
        all_in_front = false;
        break;
      }
      const double column = pinhole.half_width + pinhole.focal * d.dot(pinhole.right) / z - 0.5;
      const double row = pinhole.half_height - pinhole.focal * d.dot(pinhole.up) / z - 0.5;
      x_min = std::min(x_min, column), x_max = std::max(x_max, column);
      y_min = std::min(y_min, row), y_max = std::max(y_max, row);
    }
    if (all_in_front) {
      const auto clamp_to = [](double v, int hi_limit) {
        return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(hi_limit) + 1.0));
      };
      column_lo = std::max(0, clamp_to(std::floor(x_min) - 1, camera.width));
      column_hi = std::min(camera.width - 1, clamp_to(std::ceil(x_max) + 1, camera.width));
      row_lo = std::max(0, clamp_to(std::floor(y_min) - 1, camera.height));
      row_hi = std::min(camera.height - 1, clamp_to(std::ceil(y_max) + 1, camera.height));
    }
  }

  SensedCloud out;
  out.cloud.viewpoint = pinhole.position;
  for (int row = row_lo; row <= row_hi; ++row) {
    for (int column = column_lo; column <= column_hi; ++column) {
      const Eigen::Vector3d d = pinhole.pixel_ray(column, row);
      const double t = caster.cast(pinhole.position, d, camera.max_range_m);
      if (t < 0.0) continue;
      const double cos_axis = d.dot(pinhole.forward);
      double depth = t * cos_axis;
      if (camera.noise_m > 0.0) depth += camera.noise_m * rng.normal();
      if (!(depth > 0.0)) continue;
      out.cloud.points.push_back(pinhole.position + d * (depth / cos_axis));
    }
  }
  out.coverage = coverage(world_mesh, camera, pinhole, caster, kCoverageSamples);
  return out;
}

double visible_area_fraction(const TriangleMesh& world_mesh, const CameraParams& camera, int samples) {
  camera.validate();
  check_mesh(world_mesh, "visible_area_fraction");
  if (samples < 1) throw std::invalid_argument("visible_area_fraction: samples must be >= 1, got " + std::to_string(samples));
  const Pinhole pinhole(camera);
  const RayCaster caster(world_mesh);
  return coverage(world_mesh, camera, pinhole, caster, samples);
}

double cast_ray(const TriangleMesh& world_mesh, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                double max_range) {
  check_mesh(world_mesh, "cast_ray");
  if (!origin.allFinite() || !direction.allFinite() || std::abs(direction.norm() - 1.0) > 1e-9)
    throw std::invalid_argument("cast_ray: origin must be finite and direction a unit vector");
  if (!(max_range > 0.0 && std::isfinite(max_range)))
    throw std::invalid_argument("cast_ray: max_range must be positive, got " + std::to_string(max_range));
  const RayCaster caster(world_mesh);
  return caster.cast(origin, direction, max_range);
}

}  // namespace basin::cloud

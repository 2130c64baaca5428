#include "basin/objects/object.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "basin/core/error.hpp"
#include "basin/objects/mass_properties.hpp"
#include "basin/objects/mesh_builder.hpp"

namespace basin::objects {
namespace {

constexpr double kUserShellThickness = 0.002;  // m, for meshes that do not enclose a volume ("2 mm" below)

using Point2 = Eigen::Vector2d;

double cross2(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain; counter-clockwise, no repeated end point.
std::vector<Point2> convex_hull(std::vector<Point2> p) {
  std::sort(p.begin(), p.end(), [](const Point2& a, const Point2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Point2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

double distance_to_segment(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double s = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + s * ab)).norm();
}

}  // namespace

bool is_closed_and_consistent(const cloud::TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return false;
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  auto key = [](std::uint32_t a, std::uint32_t b) { return (static_cast<std::uint64_t>(a) << 32) | b; };
  const int n = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.triangles) {
    for (int i = 0; i < 3; ++i) {
      const int a = t[i], b = t[(i + 1) % 3];
      if (a < 0 || a >= n || b < 0 || b >= n || a == b) return false;
      if (++directed[key(a, b)] > 1) return false;
    }
  }
  for (const auto& [k, count] : directed) {
    const std::uint32_t a = static_cast<std::uint32_t>(k >> 32), b = static_cast<std::uint32_t>(k & 0xffffffffu);
    if (!directed.count(key(b, a))) return false;
  }
  return true;
}

void MeshImport::validate() const {
  auto text = [](double v) {
    char b[48];
    std::snprintf(b, sizeof b, "%g", v);
    return std::string(b);
  };
  if (!(scale > 0.0) || !std::isfinite(scale)) throw std::invalid_argument("mesh import: scale must be finite and > 0, got " + text(scale));
  if (!(density > 0.0) || !std::isfinite(density))
    throw std::invalid_argument("mesh import: density must be finite and > 0 (kg/m^3), got " + text(density));
  if (!(mass_kg >= 0.0) || !std::isfinite(mass_kg))
    throw std::invalid_argument("mesh import: mass must be finite and >= 0 (kg; 0: from the density), got " + text(mass_kg));
  up_axis_rotation(up);
}

Eigen::Matrix3d up_axis_rotation(const std::string& up) {
  Eigen::Matrix3d r;
  // Rows give the new (x, y, z) in terms of the old: z' is always the named axis.
  if (up == "+z" || up == "z")
    r << 1, 0, 0, 0, 1, 0, 0, 0, 1;
  else if (up == "-z")
    r << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // half turn about x
  else if (up == "+y" || up == "y")
    r << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // quarter turn about x: (x, y, z) -> (x, -z, y)
  else if (up == "-y")
    r << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // (x, y, z) -> (x, z, -y)
  else if (up == "+x" || up == "x")
    r << 0, 0, -1, 0, 1, 0, 1, 0, 0;  // quarter turn about y: (x, y, z) -> (-z, y, x)
  else if (up == "-x")
    r << 0, 0, 1, 0, 1, 0, -1, 0, 0;  // (x, y, z) -> (z, y, -x)
  else
    throw std::invalid_argument("mesh import: unknown up axis '" + up + "'; valid: +z, -z, +y, -y, +x, -x");
  return r;
}

Object object_from_mesh(const cloud::TriangleMesh& input, const std::string& name, const MeshImport& import) {
  import.validate();
  if (input.triangles.empty()) throw std::invalid_argument("object_from_mesh: mesh '" + name + "' has no triangles");
  Object o;
  o.name = name;
  o.set = "user";
  o.mesh = input;
  const Eigen::Matrix3d turn = import.scale * up_axis_rotation(import.up);
  for (Eigen::Vector3d& v : o.mesh.vertices) v = turn * v;
  const double extent = (o.mesh.max_corner() - o.mesh.min_corner()).maxCoeff();
  if (!(extent >= kMinUserExtent && extent <= kMaxUserExtent)) {
    char b[320];
    std::snprintf(b, sizeof b,
                  "mesh '%s' spans %.4g m at its widest (scale %g); basin's lengths are metres and a graspable object "
                  "spans %g-%g m: a mesh in millimetres needs scale 0.001, in centimetres 0.01",
                  name.c_str(), extent, import.scale, kMinUserExtent, kMaxUserExtent);
    throw std::invalid_argument(b);
  }
  const double density = import.density;
  const bool closed = is_closed_and_consistent(o.mesh);
  MassProperties mp;
  if (closed) {
    if (signed_volume(o.mesh) < 0.0) o.mesh = flipped(o.mesh);
    mp = solid_mass_properties(o.mesh, density);
  }
  char rho[32];
  std::snprintf(rho, sizeof rho, "%g", density);
  if (!closed || !(mp.mass > 0.0)) {
    mp = shell_mass_properties(o.mesh, density, kUserShellThickness);
    o.material = std::string("user mesh, not closed: a 2 mm shell of ") + rho + " kg/m^3";
    o.wall_thickness_m = kUserShellThickness;
  } else {
    o.material = std::string("user mesh, closed: a solid of ") + rho + " kg/m^3";
  }
  if (import.mass_kg > 0.0) {
    if (!(mp.mass > 0.0)) throw std::invalid_argument("object_from_mesh: mesh '" + name + "' encloses no volume and has no area");
    const double k = import.mass_kg / mp.mass;
    char b[96];
    std::snprintf(b, sizeof b, ", scaled to the given mass %g kg (%g kg/m^3)", import.mass_kg, density * k);
    o.material += b;
    mp.mass = import.mass_kg;
    mp.inertia *= k;
  }
  o.description = "user mesh " + name;
  apply_mass_and_bounds(o, mp);
  const Eigen::Vector3d c = 0.5 * (o.bounds_min + o.bounds_max);
  o.table_T_object = Pose(Eigen::Vector3d(-c.x(), -c.y(), -o.bounds_min.z()), Eigen::Quaterniond::Identity());
  return o;
}

Object object_from_mesh(const cloud::TriangleMesh& mesh, const std::string& name, double density) {
  MeshImport import;
  import.density = density;
  return object_from_mesh(mesh, name, import);
}

Object object_from_mesh(const std::string& path, const MeshImport& import) {
  import.validate();
  const cloud::TriangleMesh mesh = cloud::load_mesh(path);
  try {
    return object_from_mesh(mesh, std::filesystem::path(path).stem().string(), import);
  } catch (const std::invalid_argument& e) {
    throw FileError(path, e.what());
  }
}

Object object_from_mesh(const std::string& path, double scale, double density) {
  MeshImport import;
  import.scale = scale;
  import.density = density;
  return object_from_mesh(path, import);
}

cloud::TriangleMesh world_mesh(const Object& object) { return transformed(object.mesh, object.table_T_object); }

cloud::CameraParams camera_looking_at(const Object& object, cloud::CameraParams camera) {
  const cloud::TriangleMesh placed = world_mesh(object);
  camera.target = 0.5 * (placed.min_corner() + placed.max_corner());
  return camera;
}

double support_margin(const Object& object, double contact_tolerance) {
  const cloud::TriangleMesh placed = world_mesh(object);
  if (placed.vertices.empty()) return -std::numeric_limits<double>::infinity();
  const double z_min = placed.min_corner().z();
  std::vector<Point2> support;
  for (const auto& v : placed.vertices)
    if (v.z() <= z_min + contact_tolerance) support.emplace_back(v.x(), v.y());
  const std::vector<Point2> hull = convex_hull(support);
  const Eigen::Vector3d com = object.table_T_object * object.centre_of_mass;
  const Point2 p(com.x(), com.y());
  double edge = std::numeric_limits<double>::infinity();
  if (hull.size() == 1) return -(p - hull[0]).norm();
  bool inside = hull.size() >= 3;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Point2& a = hull[i];
    const Point2& b = hull[(i + 1) % hull.size()];
    edge = std::min(edge, distance_to_segment(p, a, b));
    if (cross2(a, b, p) < 0) inside = false;
  }
  return inside ? edge : -edge;
}

}  // namespace basin::objects

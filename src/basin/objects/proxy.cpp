// basin/objects/proxy.cpp — see proxy.hpp.
#include "basin/objects/proxy.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Dense>

#include "basin/objects/mass_properties.hpp"
#include "basin/objects/mesh_builder.hpp"
#include "basin/objects/shape.hpp"

namespace basin::objects {
namespace {

// Kasa's algebraic circle fit to points in the plane: least squares on
// x² + y² = 2 c·p + (r² − |c|²). False for fewer than 10 points or a degenerate fit.
bool fit_circle(const std::vector<Eigen::Vector2d>& p, Eigen::Vector2d& centre, double& radius) {
  if (p.size() < 10) return false;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(p.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    a(r, 0) = p[i].x();
    a(r, 1) = p[i].y();
    a(r, 2) = 1.0;
    b(r) = p[i].squaredNorm();
  }
  const Eigen::Vector3d s = a.colPivHouseholderQr().solve(b);
  const Eigen::Vector2d c(0.5 * s(0), 0.5 * s(1));
  const double r2 = s(2) + c.squaredNorm();
  if (!(r2 > 0) || !std::isfinite(r2)) return false;
  centre = c;
  radius = std::sqrt(r2);
  return true;
}

double median_of(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void require_positive(double v, const char* field) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("proxy options: ") + field + " must be finite and > 0, got " + std::to_string(v));
}

/// The cloud's points above the table (z > 5 mm), and their projections on the table.
std::vector<Eigen::Vector3d> points_above_table(const cloud::PointCloud& cloud, std::vector<Eigen::Vector2d>& xy) {
  std::vector<Eigen::Vector3d> pts;
  for (const Eigen::Vector3d& p : cloud.points) {
    if (!p.allFinite()) throw std::invalid_argument("proxy_from_cloud: the cloud holds a non-finite point");
    if (p.z() > 0.005) {
      pts.push_back(p);
      xy.emplace_back(p.x(), p.y());
    }
  }
  if (pts.size() < kMinProxyPoints)
    throw std::invalid_argument("proxy_from_cloud: " + std::to_string(pts.size()) + " points above the table, need " +
                                std::to_string(kMinProxyPoints));
  return pts;
}

/// The vertical axis and radius: a circle fit, refitted four times on its inliers.
void fit_axis(const std::vector<Eigen::Vector2d>& xy, Eigen::Vector2d& c, double& r) {
  if (!fit_circle(xy, c, r)) throw std::invalid_argument("proxy_from_cloud: no circle fits the cloud's points");
  for (int it = 0; it < 4; ++it) {
    std::vector<double> res;
    res.reserve(xy.size());
    for (const Eigen::Vector2d& q : xy) res.push_back(std::abs((q - c).norm() - r));
    const double tol = std::max(0.01, 3.0 * median_of(res));
    std::vector<Eigen::Vector2d> in;
    for (std::size_t i = 0; i < xy.size(); ++i)
      if (res[i] < tol) in.push_back(xy[i]);
    Eigen::Vector2d c2;
    double r2 = 0;
    if (!fit_circle(in, c2, r2)) break;
    c = c2;
    r = r2;
  }
}

/// Height bands of equal height from the table up to the wall's top (at least two).
struct Bands {
  int count;
  double height;
  int of(double z) const { return std::min(count - 1, static_cast<int>(z / height)); }
};

/// The wall's radius in each band: the median distance from the axis of the band's wall
/// points (points within 4 cm of the fitted radius r, five at least); a band without
/// takes the nearest band's radius (below first), or r when there is none.
std::vector<double> band_radii(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector2d& c, double r,
                               const Bands& bands) {
  const int nb = bands.count;
  std::vector<std::vector<double>> rho(static_cast<std::size_t>(nb));
  for (const Eigen::Vector3d& p : pts) {
    const double q = (Eigen::Vector2d(p.x(), p.y()) - c).norm();
    if (std::abs(q - r) > 0.04) continue;  // far off the fitted radius: not the wall
    rho[static_cast<std::size_t>(bands.of(p.z()))].push_back(q);
  }
  std::vector<double> rb(static_cast<std::size_t>(nb), -1.0);
  for (std::size_t k = 0; k < rb.size(); ++k)
    if (rho[k].size() >= 5) rb[k] = median_of(rho[k]);
  for (int k = 0; k < nb; ++k) {  // empty bands: the nearest band's radius (below first)
    if (rb[static_cast<std::size_t>(k)] >= 0) continue;
    double fill = -1;
    for (int d = 1; d < nb && fill < 0; ++d) {
      if (k - d >= 0 && rb[static_cast<std::size_t>(k - d)] > 0) fill = rb[static_cast<std::size_t>(k - d)];
      else if (k + d < nb && rb[static_cast<std::size_t>(k + d)] > 0) fill = rb[static_cast<std::size_t>(k + d)];
    }
    rb[static_cast<std::size_t>(k)] = fill < 0 ? r : fill;
  }
  return rb;
}

/// The wall's midline (half a wall thickness h inside the measured radii): a flat bottom,
/// then one point per band up to zmax − h, its slope limited to 0.6.
Profile wall_midline(const std::vector<double>& rb, const Bands& bands, double zmax, double h) {
  auto mid_radius = [&](double x) { return std::max(0.01, x - h); };
  Profile mid;
  mid.push_back({0.0, h});
  mid.push_back({mid_radius(rb[0]), h});
  double prev = mid_radius(rb[0]);
  for (int k = 0; k < bands.count; ++k) {
    const double z = std::min(zmax - h, (k + 1) * bands.height);
    if (z <= mid.back().y() + 0.003) continue;
    const double dz = z - mid.back().y();
    const double rr = std::clamp(mid_radius(rb[static_cast<std::size_t>(k)]), prev - 0.6 * dz, prev + 0.6 * dz);
    mid.push_back({rr, z});
    prev = rr;
  }
  if (mid.size() < 3) mid.push_back({prev, zmax - h});
  return mid;
}

/// Points outside the wall: a box on each voxel they fall in (object frame: the axis at the
/// origin), added to the shapes, the mesh and the mass at the handle's density.
void add_handle_boxes(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector2d& c, const std::vector<double>& rb,
                      const Bands& bands, const ProxyOptions& options, double density, Object& o,
                      MassProperties& mass) {
  std::set<std::tuple<int, int, int>> voxels;
  const double v = options.handle_voxel;
  const Eigen::Vector3d origin(c.x(), c.y(), 0.0);
  for (const Eigen::Vector3d& p : pts) {
    const double q = (Eigen::Vector2d(p.x(), p.y()) - c).norm();
    if (q <= rb[static_cast<std::size_t>(bands.of(p.z()))] + options.handle_margin) continue;
    const Eigen::Vector3d a = (p - origin) / v;
    voxels.insert({static_cast<int>(std::floor(a.x())), static_cast<int>(std::floor(a.y())), static_cast<int>(std::floor(a.z()))});
  }
  for (const auto& [i, j, k] : voxels) {
    const Pose at(Eigen::Vector3d((i + 0.5) * v, (j + 0.5) * v, (k + 0.5) * v), Eigen::Quaterniond::Identity());
    o.shapes.push_back(make_box(at, Eigen::Vector3d::Constant(v)));
    const cloud::TriangleMesh box = transformed(box_mesh(Eigen::Vector3d::Constant(v)), at);
    mass += solid_mass_properties(box, options.handle_density_fraction * density);
    o.mesh.append(box);
  }
}

}  // namespace

void ProxyOptions::validate() const {
  require_positive(wall_thickness, "wall_thickness");
  require_positive(band, "band");
  require_positive(areal_density, "areal_density");
  require_positive(handle_margin, "handle_margin");
  require_positive(handle_voxel, "handle_voxel");
  require_positive(handle_density_fraction, "handle_density_fraction");
  if (!(wall_chord_tolerance >= 0 && wall_chord_tolerance <= kMaxWallChordTolerance))
    throw std::invalid_argument("proxy options: wall_chord_tolerance must be in [0, " + std::to_string(kMaxWallChordTolerance) +
                                "] m, got " + std::to_string(wall_chord_tolerance));
  check_wall_box_width(wall_box_width, "proxy options");
  if (segments < 8) throw std::invalid_argument("proxy options: segments must be >= 8, got " + std::to_string(segments));
  if (band < 2.0 * wall_thickness)
    throw std::invalid_argument("proxy options: band (" + std::to_string(band) + ") must be at least twice wall_thickness");
}

Object proxy_from_cloud(const cloud::PointCloud& cloud, const ProxyOptions& options) {
  options.validate();
  const double t = options.wall_thickness, h = 0.5 * t, band = options.band;
  std::vector<Eigen::Vector2d> xy;
  const std::vector<Eigen::Vector3d> pts = points_above_table(cloud, xy);
  Eigen::Vector2d c;
  double r = 0;
  fit_axis(xy, c, r);

  // The wall's top: the cloud's highest point; the radius profile by height band.
  double zmax = 0;
  for (const Eigen::Vector3d& p : pts) zmax = std::max(zmax, p.z());
  const Bands bands{std::max(2, static_cast<int>(std::ceil(zmax / band))), band};
  const std::vector<double> rb = band_radii(pts, c, r, bands);
  const Profile mid = wall_midline(rb, bands, zmax, h);

  Object o;
  o.name = "proxy";
  o.set = "user";
  o.description = "open: a proxy body of revolution guessed from one view (objects/proxy.hpp)";
  o.grasp_types = {"rim", "pinch", "handle"};
  o.material = "a thin wall of " + std::to_string(options.areal_density) + " kg/m^2 (a prior, not measured)";
  o.wall_thickness_m = t;
  const ShellProfile shell = thick_profile(mid, t, 3);
  const cloud::TriangleMesh material = revolve(shell.polygon, options.segments);
  const double density = options.areal_density / t;
  MassProperties mass = solid_mass_properties(material, density);
  o.shapes = wall_shapes(options.wall_chord_tolerance > 0 ? simplify(mid, options.wall_chord_tolerance, {1}) : mid, t,
                         options.wall_box_width, 12, wall_max_boxes(options.wall_box_width));
  o.mesh = material;
  add_handle_boxes(pts, c, rb, bands, options, density, o, mass);
  apply_mass_and_bounds(o, mass);
  o.table_T_object = Pose(Eigen::Vector3d(c.x(), c.y(), 0.0), Eigen::Quaterniond::Identity());
  return o;
}

}  // namespace basin::objects

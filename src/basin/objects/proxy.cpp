// basin/objects/proxy.cpp — see proxy.hpp.
#include "basin/objects/proxy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

// Calls visit(i, j, k) for every unit cell [i, i+1) x [j, j+1) x [k, k+1) the segment from a to b
// passes through, in order from a's (Amanatides and Woo's traversal); a == b: a's cell only.
template <typename Visit>
void voxel_walk(const Eigen::Vector3d& a, const Eigen::Vector3d& b, Visit visit) {
  Eigen::Vector3i cell(static_cast<int>(std::floor(a.x())), static_cast<int>(std::floor(a.y())),
                       static_cast<int>(std::floor(a.z())));
  const Eigen::Vector3i last(static_cast<int>(std::floor(b.x())), static_cast<int>(std::floor(b.y())),
                             static_cast<int>(std::floor(b.z())));
  const Eigen::Vector3d d = b - a;
  Eigen::Vector3i step;
  Eigen::Vector3d t_next, t_delta;  // segment parameter of the next boundary per axis, and per cell
  for (int ax = 0; ax < 3; ++ax) {
    step[ax] = d[ax] > 0 ? 1 : (d[ax] < 0 ? -1 : 0);
    if (step[ax] == 0) {
      t_next[ax] = t_delta[ax] = std::numeric_limits<double>::infinity();
    } else {
      const double boundary = step[ax] > 0 ? cell[ax] + 1.0 : static_cast<double>(cell[ax]);
      t_next[ax] = (boundary - a[ax]) / d[ax];
      t_delta[ax] = 1.0 / std::abs(d[ax]);
    }
  }
  visit(cell.x(), cell.y(), cell.z());
  const int n = (last - cell).cwiseAbs().sum();
  for (int s = 0; s < n; ++s) {
    int ax = 0;
    if (t_next[1] < t_next[ax]) ax = 1;
    if (t_next[2] < t_next[ax]) ax = 2;
    if (t_next[ax] > 1.0) break;
    cell[ax] += step[ax];
    t_next[ax] += t_delta[ax];
    visit(cell.x(), cell.y(), cell.z());
  }
}

void require_positive(double v, const char* field) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("proxy options: ") + field + " must be finite and > 0, got " + std::to_string(v));
}

}  // namespace

void ProxyOptions::validate() const {
  require_positive(wall_thickness, "wall_thickness");
  require_positive(band, "band");
  require_positive(areal_density, "areal_density");
  require_positive(mass_exponent, "mass_exponent");
  require_positive(handle_margin, "handle_margin");
  require_positive(handle_voxel, "handle_voxel");
  require_positive(handle_density_fraction, "handle_density_fraction");
  require_positive(rim_slab, "rim_slab");
  if (!(handle_depth >= 0 && handle_depth <= kMaxHandleDepth))
    throw std::invalid_argument("proxy options: handle_depth must be in [0, " + std::to_string(kMaxHandleDepth) + "] m, got " +
                                std::to_string(handle_depth));
  if (!(rim_fraction >= 0 && rim_fraction <= 1))
    throw std::invalid_argument("proxy options: rim_fraction must be in [0, 1], got " + std::to_string(rim_fraction));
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
  std::vector<Eigen::Vector3d> pts;
  std::vector<Eigen::Vector2d> xy;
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
  if (options.handle_depth > 0) {  // the rays need a camera outside the cloud (not the default origin)
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& p : pts) box.extend(p);
    if (!cloud.viewpoint.allFinite() || !(cloud.viewpoint.z() > 0.0) || box.contains(cloud.viewpoint))
      throw std::invalid_argument("proxy_from_cloud: handle_depth needs the cloud's viewpoint (its camera) above the table and "
                                  "outside its points' box");
  }

  // The vertical axis: a circle fit, refitted on its inliers.
  Eigen::Vector2d c;
  double r = 0;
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

  // The wall's top: the rim, seen from above, is the densest slab of the cloud; the wall ends
  // one slab over the highest slab holding rim_fraction of the densest one's points (the rim's
  // last millimetres). Points above it are not the wall (a bail, a handle raised over the rim).
  double ztop = 0;
  for (const Eigen::Vector3d& p : pts) ztop = std::max(ztop, p.z());
  double zmax = ztop;  // the wall's top
  if (options.rim_fraction > 0) {
    const int ns = std::max(1, static_cast<int>(std::ceil(ztop / options.rim_slab)));
    std::vector<int> count(static_cast<std::size_t>(ns), 0);
    for (const Eigen::Vector3d& p : pts) ++count[static_cast<std::size_t>(std::min(ns - 1, static_cast<int>(p.z() / options.rim_slab)))];
    const int densest = *std::max_element(count.begin(), count.end());
    int rim = ns - 1;
    while (rim > 0 && count[static_cast<std::size_t>(rim)] < options.rim_fraction * densest) --rim;
    const double cut = (rim + 2) * options.rim_slab;
    zmax = 0;
    for (const Eigen::Vector3d& p : pts)
      if (p.z() < cut) zmax = std::max(zmax, p.z());
  }
  auto above_wall = [&](const Eigen::Vector3d& p) { return p.z() > zmax; };

  // The radius profile by height band.
  const int nb = std::max(2, static_cast<int>(std::ceil(zmax / band)));
  auto band_of = [&](double z) { return std::min(nb - 1, static_cast<int>(z / band)); };
  std::vector<std::vector<double>> rho(static_cast<std::size_t>(nb));
  for (const Eigen::Vector3d& p : pts) {
    const double q = (Eigen::Vector2d(p.x(), p.y()) - c).norm();
    if (std::abs(q - r) > 0.04 || above_wall(p)) continue;  // far off the fitted radius or above the rim: not the wall
    rho[static_cast<std::size_t>(band_of(p.z()))].push_back(q);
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

  // The wall's midline: a flat bottom, then one point per band, slope-limited.
  auto mid_radius = [&](double x) { return std::max(0.01, x - h); };
  Profile mid;
  mid.push_back({0.0, h});
  mid.push_back({mid_radius(rb[0]), h});
  double prev = mid_radius(rb[0]);
  for (int k = 0; k < nb; ++k) {
    const double z = std::min(zmax - h, (k + 1) * band);
    if (z <= mid.back().y() + 0.003) continue;
    const double dz = z - mid.back().y();
    const double rr = std::clamp(mid_radius(rb[static_cast<std::size_t>(k)]), prev - 0.6 * dz, prev + 0.6 * dz);
    mid.push_back({rr, z});
    prev = rr;
  }
  if (mid.size() < 3) mid.push_back({prev, zmax - h});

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

  // Points outside the wall: boxes on their voxels (object frame: the axis at the origin);
  // with handle_depth, also every voxel the segment from the point to handle_depth behind it
  // along the view ray passes through (voxel_walk), those under the table left out.
  std::set<std::tuple<int, int, int>> voxels;
  const double v = options.handle_voxel;
  const Eigen::Vector3d origin(c.x(), c.y(), 0.0);
  for (const Eigen::Vector3d& p : pts) {
    const double q = (Eigen::Vector2d(p.x(), p.y()) - c).norm();
    if (!above_wall(p) && q <= rb[static_cast<std::size_t>(band_of(p.z()))] + options.handle_margin) continue;
    const Eigen::Vector3d a = (p - origin) / v;
    const Eigen::Vector3d b = options.handle_depth > 0 ? a + (options.handle_depth / v) * (p - cloud.viewpoint).normalized() : a;
    voxel_walk(a, b, [&](int i, int j, int k) {
      if (k >= 0) voxels.insert({i, j, k});
    });
  }
  for (const auto& [i, j, k] : voxels) {
    const Pose at(Eigen::Vector3d((i + 0.5) * v, (j + 0.5) * v, (k + 0.5) * v), Eigen::Quaterniond::Identity());
    o.shapes.push_back(make_box(at, Eigen::Vector3d::Constant(v)));
    const cloud::TriangleMesh box = transformed(box_mesh(Eigen::Vector3d::Constant(v)), at);
    mass += solid_mass_properties(box, options.handle_density_fraction * density);
    o.mesh.append(box);
  }
  if (options.mass_exponent != 1.0) {  // the size-aware prior: every density scaled by one factor
    const double area = mass.mass / options.areal_density;  // what the linear prior multiplies, m^2
    const double scale = options.areal_density * std::pow(area, options.mass_exponent) / mass.mass;
    mass.mass *= scale;
    mass.inertia *= scale;
    o.material = "a thin wall, " + std::to_string(mass.mass) + " kg from its area by a size-aware prior (not measured)";
  }
  apply_mass_and_bounds(o, mass);
  o.table_T_object = Pose(Eigen::Vector3d(c.x(), c.y(), 0.0), Eigen::Quaterniond::Identity());
  return o;
}

}  // namespace basin::objects

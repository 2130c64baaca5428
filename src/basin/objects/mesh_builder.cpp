#include "basin/objects/mesh_builder.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

namespace basin::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kAxisEps = 1e-12;
// Sharpest corner accepted by the offsetting and mitring code: the mitre factor
// 1 / cos(half turn) stays below 1 / 0.34 ≈ 3 (turns up to about 140°).
constexpr double kMinHalfTurnCos = 0.34;

bool finite2(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }
bool finite3(const Eigen::Vector3d& p) { return p.allFinite(); }

std::string fmt(double v) { return std::to_string(v); }

double signed_area(const Profile& polygon) {
  double a = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % polygon.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

// Rotation taking unit vector a onto unit vector b (the smallest one).
Eigen::Matrix3d rotation_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

Eigen::Vector3d any_perpendicular(const Eigen::Vector3d& d) {
  const Eigen::Vector3d axis = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return (axis - axis.dot(d) * d).normalized();
}

template <typename V>
void douglas_peucker(const std::vector<V>& p, int i0, int i1, double tol, std::vector<bool>& keep) {
  if (i1 <= i0 + 1) return;
  const V a = p[i0], b = p[i1];
  const V ab = b - a;
  const double l2 = ab.squaredNorm();
  double worst = -1.0;
  int at = -1;
  for (int i = i0 + 1; i < i1; ++i) {
    const double s = l2 > 0 ? std::clamp((p[i] - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    const double dist = (p[i] - (a + s * ab)).norm();
    if (dist > worst) worst = dist, at = i;
  }
  if (worst > tol) {
    keep[at] = true;
    douglas_peucker(p, i0, at, tol, keep);
    douglas_peucker(p, at, i1, tol, keep);
  }
}

template <typename V>
std::vector<V> simplify_any(const std::vector<V>& p, double tol, const std::vector<int>& always) {
  const int n = static_cast<int>(p.size());
  if (n <= 2) return p;
  std::vector<bool> keep(n, false);
  keep[0] = keep[n - 1] = true;
  for (int i : always) keep[(i % n + n) % n] = true;
  int prev = 0;
  for (int i = 1; i < n; ++i) {
    if (!keep[i]) continue;
    douglas_peucker(p, prev, i, tol, keep);
    prev = i;
  }
  std::vector<V> out;
  for (int i = 0; i < n; ++i)
    if (keep[i]) out.push_back(p[i]);
  return out;
}

/// The profile checked (at least 3 finite vertices, r ≥ 0, counter-clockwise) with radii
/// within kAxisEps of the axis set to 0.
Profile checked_profile(const Profile& polygon_in, int segments) {
  const int n = static_cast<int>(polygon_in.size());
  if (n < 3) throw std::invalid_argument("revolve: profile needs at least 3 vertices, got " + std::to_string(n));
  if (segments < 3) throw std::invalid_argument("revolve: segments must be >= 3, got " + std::to_string(segments));
  Profile polygon = polygon_in;
  for (int i = 0; i < n; ++i) {
    if (!finite2(polygon[i])) throw std::invalid_argument("revolve: profile vertex " + std::to_string(i) + " is not finite");
    if (polygon[i].x() < -kAxisEps)
      throw std::invalid_argument("revolve: profile vertex " + std::to_string(i) + " has r = " + fmt(polygon[i].x()) + " < 0");
    if (polygon[i].x() < kAxisEps) polygon[i].x() = 0.0;
  }
  if (signed_area(polygon) <= 0.0)
    throw std::invalid_argument("revolve: profile must be counter-clockwise in (r, z) (material on its left)");
  return polygon;
}

/// The revolved vertices: one pole for a profile vertex on the axis, else a ring of
/// `segments` at φ_j = 2π j / segments; vid(i, j) is vertex i's at angle j (any j).
class RevolveGrid {
 public:
  RevolveGrid(const Profile& polygon, int segments, cloud::TriangleMesh& mesh)
      : polygon_(polygon), n_(segments), base_(polygon.size()) {
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      base_[i] = static_cast<int>(mesh.vertices.size());
      const double r = polygon[i].x(), z = polygon[i].y();
      if (on_axis(static_cast<int>(i))) {
        mesh.vertices.emplace_back(0.0, 0.0, z);
      } else {
        for (int j = 0; j < n_; ++j) {
          const double phi = 2.0 * kPi * j / n_;
          mesh.vertices.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
        }
      }
    }
  }

  bool on_axis(int i) const { return polygon_[i].x() == 0.0; }
  int vid(int i, int j) const { return on_axis(i) ? base_[i] : base_[i] + ((j % n_) + n_) % n_; }

 private:
  const Profile& polygon_;
  int n_;
  std::vector<int> base_;
};

/// The (edge, segment) cells the holes remove, each hole checked: in range, off the axis,
/// overlapping no other.
std::set<std::pair<int, int>> removed_cells(const std::vector<RevolveHole>& holes, int n, int segments,
                                            const RevolveGrid& grid) {
  std::set<std::pair<int, int>> removed;  // (edge, segment)
  for (const RevolveHole& h : holes) {
    const std::string what = "revolve: hole (outer edge " + std::to_string(h.outer_edge) + ", inner edge " +
                             std::to_string(h.inner_edge) + ", segment " + std::to_string(h.segment) + ")";
    if (h.outer_edge < 0 || h.outer_edge >= n || h.inner_edge < 0 || h.inner_edge >= n || h.segment < 0 ||
        h.segment >= segments || h.outer_edge == h.inner_edge)
      throw std::invalid_argument(what + " is out of range");
    const int ea = h.outer_edge, eb = (h.outer_edge + 1) % n, fa = h.inner_edge, fb = (h.inner_edge + 1) % n;
    if (grid.on_axis(ea) || grid.on_axis(eb) || grid.on_axis(fa) || grid.on_axis(fb))
      throw std::invalid_argument(what + " touches the axis");
    if (!removed.insert({h.outer_edge, h.segment}).second || !removed.insert({h.inner_edge, h.segment}).second)
      throw std::invalid_argument(what + " overlaps another hole");
  }
  return removed;
}

/// The surface of revolution: every profile edge off the axis swept through every segment
/// not removed, as triangles (one at a pole) wound outwards.
void add_revolved_cells(int n, int segments, const RevolveGrid& grid, const std::set<std::pair<int, int>>& removed,
                        cloud::TriangleMesh& mesh) {
  auto add = [&](int a, int b, int c) { mesh.triangles.emplace_back(a, b, c); };
  for (int e = 0; e < n; ++e) {
    const int ia = e, ib = (e + 1) % n;
    if (grid.on_axis(ia) && grid.on_axis(ib)) continue;
    for (int j = 0; j < segments; ++j) {
      if (removed.count({e, j})) continue;
      // Outward order of the cell: (a, j), (a, j+1), (b, j+1), (b, j).
      if (grid.on_axis(ia)) {
        add(grid.vid(ia, 0), grid.vid(ib, j + 1), grid.vid(ib, j));
      } else if (grid.on_axis(ib)) {
        add(grid.vid(ia, j), grid.vid(ia, j + 1), grid.vid(ib, 0));
      } else {
        add(grid.vid(ia, j), grid.vid(ia, j + 1), grid.vid(ib, j + 1));
        add(grid.vid(ia, j), grid.vid(ib, j + 1), grid.vid(ib, j));
      }
    }
  }
}

/// Hole walls: each directed boundary edge u → v of the removed outer cell is now needed
/// by the wall quad (u, v, v', u'), where ' is the matching inner vertex; the removed
/// inner cell ran v' → u', which the quad supplies as well.
void add_hole_walls(const std::vector<RevolveHole>& holes, int n, const RevolveGrid& grid, cloud::TriangleMesh& mesh) {
  auto add = [&](int a, int b, int c) { mesh.triangles.emplace_back(a, b, c); };
  for (const RevolveHole& h : holes) {
    const int a = h.outer_edge, b = (h.outer_edge + 1) % n;
    const int ai = (h.inner_edge + 1) % n, bi = h.inner_edge;  // inner counterparts of a, b
    const int j = h.segment;
    const std::pair<int, int> outer_edges[4][2] = {{{a, j}, {a, j + 1}},
                                                   {{a, j + 1}, {b, j + 1}},
                                                   {{b, j + 1}, {b, j}},
                                                   {{b, j}, {a, j}}};
    auto inner_of = [&](int i) { return i == a ? ai : bi; };
    for (const auto& uv : outer_edges) {
      const int u = grid.vid(uv[0].first, uv[0].second), v = grid.vid(uv[1].first, uv[1].second);
      const int ui = grid.vid(inner_of(uv[0].first), uv[0].second), vi = grid.vid(inner_of(uv[1].first), uv[1].second);
      add(u, v, vi);
      add(u, vi, ui);
    }
  }
}

/// The unit direction of each path segment, the arguments checked first.
std::vector<Eigen::Vector3d> tube_directions(const Polyline& path, double radius, int sides) {
  const int m = static_cast<int>(path.size());
  if (m < 2) throw std::invalid_argument("sweep_tube: path needs at least 2 points, got " + std::to_string(m));
  if (!(radius > 0.0) || !std::isfinite(radius)) throw std::invalid_argument("sweep_tube: radius must be positive, got " + fmt(radius));
  if (sides < 3) throw std::invalid_argument("sweep_tube: sides must be >= 3, got " + std::to_string(sides));
  std::vector<Eigen::Vector3d> d(m - 1);
  for (int k = 0; k + 1 < m; ++k) {
    if (!finite3(path[k]) || !finite3(path[k + 1])) throw std::invalid_argument("sweep_tube: path point is not finite");
    const Eigen::Vector3d s = path[k + 1] - path[k];
    if (s.norm() < 1e-9) throw std::invalid_argument("sweep_tube: path points " + std::to_string(k) + " and " + std::to_string(k + 1) + " coincide");
    d[k] = s.normalized();
  }
  return d;
}

/// The tube's vertices ring by ring, start cap to end cap, then its triangles.
class TubeBuilder {
 public:
  explicit TubeBuilder(int sides) : sides_(sides) {}

  /// A ring of radius r about c in the plane of u, v; with a mitre, projected along
  /// *mitre_dir onto the plane through c normal to *mitre_normal.
  void add_ring(const Eigen::Vector3d& c, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double r,
                const Eigen::Vector3d* mitre_dir, const Eigen::Vector3d* mitre_normal) {
    std::vector<int> ring;
    for (int k = 0; k < sides_; ++k) {
      const double a = 2.0 * kPi * k / sides_;
      Eigen::Vector3d p = c + r * (std::cos(a) * u + std::sin(a) * v);
      if (mitre_dir) p -= ((p - c).dot(*mitre_normal) / mitre_dir->dot(*mitre_normal)) * (*mitre_dir);
      ring.push_back(static_cast<int>(mesh_.vertices.size()));
      mesh_.vertices.push_back(p);
    }
    rings_.push_back(std::move(ring));
  }

  /// A single vertex (a cap's pole or a flat end's centre); returns its index.
  int add_vertex(const Eigen::Vector3d& p) {
    mesh_.vertices.push_back(p);
    return static_cast<int>(mesh_.vertices.size()) - 1;
  }

  /// The end fans about start_vertex and end_vertex, then the bands between the rings.
  cloud::TriangleMesh finish(int start_vertex, int end_vertex) {
    for (int k = 0; k < sides_; ++k) {
      const int k1 = (k + 1) % sides_;
      mesh_.triangles.emplace_back(start_vertex, rings_.front()[k1], rings_.front()[k]);
      mesh_.triangles.emplace_back(end_vertex, rings_.back()[k], rings_.back()[k1]);
    }
    for (std::size_t i = 0; i + 1 < rings_.size(); ++i) {
      for (int k = 0; k < sides_; ++k) {
        const int k1 = (k + 1) % sides_;
        const int a = rings_[i][k], b = rings_[i][k1], c = rings_[i + 1][k1], dd = rings_[i + 1][k];
        mesh_.triangles.emplace_back(a, b, c);
        mesh_.triangles.emplace_back(a, c, dd);
      }
    }
    return std::move(mesh_);
  }

 private:
  int sides_;
  cloud::TriangleMesh mesh_;
  std::vector<std::vector<int>> rings_;
};

constexpr int kCapRings = 4;  // rings on a hemispherical cap, excluding the pole

}  // namespace

cloud::TriangleMesh revolve(const Profile& polygon_in, int segments, const std::vector<RevolveHole>& holes) {
  const Profile polygon = checked_profile(polygon_in, segments);
  const int n = static_cast<int>(polygon.size());
  cloud::TriangleMesh mesh;
  const RevolveGrid grid(polygon, segments, mesh);
  const std::set<std::pair<int, int>> removed = removed_cells(holes, n, segments, grid);
  add_revolved_cells(n, segments, grid, removed, mesh);
  add_hole_walls(holes, n, grid, mesh);
  return mesh;
}

ShellProfile thick_profile(const Profile& midline, double thickness, int rim_points) {
  const int n = static_cast<int>(midline.size());
  if (n < 2) throw std::invalid_argument("thick_profile: midline needs at least 2 points, got " + std::to_string(n));
  if (!(thickness > 0.0) || !std::isfinite(thickness))
    throw std::invalid_argument("thick_profile: thickness must be positive, got " + fmt(thickness));
  if (rim_points < 0) throw std::invalid_argument("thick_profile: rim_points must be >= 0");
  for (int i = 0; i < n; ++i)
    if (!finite2(midline[i])) throw std::invalid_argument("thick_profile: midline point " + std::to_string(i) + " is not finite");
  if (std::abs(midline[0].x()) > kAxisEps)
    throw std::invalid_argument("thick_profile: the midline must start on the axis (r = 0), got r = " + fmt(midline[0].x()));

  std::vector<Eigen::Vector2d> d(n - 1), nr(n - 1);
  for (int k = 0; k + 1 < n; ++k) {
    const Eigen::Vector2d s = midline[k + 1] - midline[k];
    if (s.norm() < 1e-9) throw std::invalid_argument("thick_profile: midline points " + std::to_string(k) + " and " + std::to_string(k + 1) + " coincide");
    d[k] = s.normalized();
    nr[k] = Eigen::Vector2d(d[k].y(), -d[k].x());  // right of travel = outside
  }
  const double h = 0.5 * thickness;
  std::vector<Eigen::Vector2d> outer(n), inner(n);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector2d off;
    if (i == 0) {
      off = h * nr[0];
    } else if (i == n - 1) {
      off = h * nr[n - 2];
    } else {
      const Eigen::Vector2d b = (nr[i - 1] + nr[i]).normalized();
      const double c = b.dot(nr[i]);
      if (!(c > kMinHalfTurnCos))
        throw std::invalid_argument("thick_profile: the midline turns too sharply at point " + std::to_string(i));
      off = (h / c) * b;
    }
    outer[i] = midline[i] + off;
    inner[i] = midline[i] - off;
  }
  outer[0].x() = inner[0].x() = 0.0;
  const bool closed = std::abs(midline[n - 1].x()) <= kAxisEps;
  if (closed) outer[n - 1].x() = inner[n - 1].x() = 0.0;
  for (int i = 0; i < n; ++i)
    if (outer[i].x() < -kAxisEps || inner[i].x() < -kAxisEps)
      throw std::invalid_argument("thick_profile: the wall crosses the axis near midline point " + std::to_string(i) +
                                  " (wall too thick for the radius there)");

  ShellProfile out;
  out.closed_vessel = closed;
  for (int i = 0; i < n; ++i) {
    out.outer_vertex.push_back(static_cast<int>(out.polygon.size()));
    out.polygon.push_back(outer[i]);
  }
  if (!closed) {
    const Eigen::Vector2d& m = midline[n - 1];
    for (int k = 1; k <= rim_points; ++k) {
      const double th = kPi * k / (rim_points + 1);
      out.polygon.push_back(m + h * (std::cos(th) * nr[n - 2] + std::sin(th) * d[n - 2]));
    }
  }
  out.inner_vertex.assign(n, 0);
  for (int i = n - 1; i >= 0; --i) {
    out.inner_vertex[i] = static_cast<int>(out.polygon.size());
    out.polygon.push_back(inner[i]);
  }
  for (auto& p : out.polygon) p.x() = std::max(0.0, p.x());
  if (signed_area(out.polygon) <= 0.0)
    throw std::invalid_argument("thick_profile: the wall profile is not counter-clockwise; the outside must lie to the "
                                "right of the midline's direction of travel");
  return out;
}

cloud::TriangleMesh sweep_tube(const Polyline& path, double radius, int sides, TubeCap start, TubeCap end) {
  const std::vector<Eigen::Vector3d> d = tube_directions(path, radius, sides);
  const int m = static_cast<int>(path.size());
  TubeBuilder tube(sides);
  Eigen::Vector3d u = any_perpendicular(d[0]);
  Eigen::Vector3d v = d[0].cross(u);

  // The start: a hemisphere's pole and rings, or a flat disc's centre.
  int start_vertex;
  if (start == TubeCap::Round) {
    start_vertex = tube.add_vertex(path[0] - radius * d[0]);
    for (int l = kCapRings - 1; l >= 1; --l) {
      const double b = 0.5 * kPi * l / kCapRings;
      tube.add_ring(path[0] - radius * std::sin(b) * d[0], u, v, radius * std::cos(b), nullptr, nullptr);
    }
  } else {
    start_vertex = tube.add_vertex(path[0]);
  }
  // The path's rings, mitred at interior points; the frame is parallel-transported.
  tube.add_ring(path[0], u, v, radius, nullptr, nullptr);
  for (int i = 1; i + 1 < m; ++i) {
    const Eigen::Vector3d& din = d[i - 1];
    const Eigen::Vector3d& dout = d[i];
    const Eigen::Vector3d mn = (din + dout).normalized();
    if (!(din.dot(mn) > kMinHalfTurnCos)) throw std::invalid_argument("sweep_tube: the path bends too sharply at point " + std::to_string(i));
    tube.add_ring(path[i], u, v, radius, &din, &mn);
    const Eigen::Matrix3d rot = rotation_between(din, dout);
    u = (rot * u).normalized();
    u = (u - u.dot(dout) * dout).normalized();
    v = dout.cross(u);
  }
  tube.add_ring(path[m - 1], u, v, radius, nullptr, nullptr);
  // The end: rings and pole, or the centre.
  int end_vertex;
  if (end == TubeCap::Round) {
    for (int l = 1; l < kCapRings; ++l) {
      const double b = 0.5 * kPi * l / kCapRings;
      tube.add_ring(path[m - 1] + radius * std::sin(b) * d[m - 2], u, v, radius * std::cos(b), nullptr, nullptr);
    }
    end_vertex = tube.add_vertex(path[m - 1] + radius * d[m - 2]);
  } else {
    end_vertex = tube.add_vertex(path[m - 1]);
  }
  return tube.finish(start_vertex, end_vertex);
}

cloud::TriangleMesh box_mesh(const Eigen::Vector3d& size, double max_cell) {
  if (!(size.minCoeff() > 0.0) || !size.allFinite())
    throw std::invalid_argument("box_mesh: extents must be positive, got " + fmt(size.x()) + " " + fmt(size.y()) + " " + fmt(size.z()));
  if (!(max_cell > 0.0)) throw std::invalid_argument("box_mesh: max_cell must be positive, got " + fmt(max_cell));
  int cells[3];
  for (int a = 0; a < 3; ++a) cells[a] = std::max(1, static_cast<int>(std::ceil(size[a] / max_cell - 1e-9)));
  cloud::TriangleMesh mesh;
  std::unordered_map<long long, int> index;
  auto vertex = [&](int i, int j, int k) {
    const long long key = (static_cast<long long>(k) * (cells[1] + 1) + j) * (cells[0] + 1) + i;
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    const int id = static_cast<int>(mesh.vertices.size());
    mesh.vertices.emplace_back(size.x() * (static_cast<double>(i) / cells[0] - 0.5),
                               size.y() * (static_cast<double>(j) / cells[1] - 0.5),
                               size.z() * (static_cast<double>(k) / cells[2] - 0.5));
    index.emplace(key, id);
    return id;
  };
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;  // e_b × e_c = e_a
    for (int side = 0; side < 2; ++side) {
      for (int ib = 0; ib < cells[b]; ++ib) {
        for (int ic = 0; ic < cells[c]; ++ic) {
          int q[4];
          const int corner[4][2] = {{ib, ic}, {ib + 1, ic}, {ib + 1, ic + 1}, {ib, ic + 1}};
          for (int t = 0; t < 4; ++t) {
            int l[3];
            l[a] = side == 0 ? 0 : cells[a];
            l[b] = corner[t][0];
            l[c] = corner[t][1];
            q[t] = vertex(l[0], l[1], l[2]);
          }
          if (side == 1) {  // normal +e_a: counter-clockwise in (b, c)
            mesh.triangles.emplace_back(q[0], q[1], q[2]);
            mesh.triangles.emplace_back(q[0], q[2], q[3]);
          } else {
            mesh.triangles.emplace_back(q[0], q[2], q[1]);
            mesh.triangles.emplace_back(q[0], q[3], q[2]);
          }
        }
      }
    }
  }
  return mesh;
}

Polyline bezier(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                const Eigen::Vector3d& p3, int n) {
  if (n < 1) throw std::invalid_argument("bezier: n must be >= 1, got " + std::to_string(n));
  Polyline out;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n, s = 1.0 - t;
    out.push_back(s * s * s * p0 + 3.0 * s * s * t * p1 + 3.0 * s * t * t * p2 + t * t * t * p3);
  }
  return out;
}

Polyline rounded_polyline(const Polyline& path, double radius, int arc_points) {
  if (path.size() < 3 || radius <= 0.0 || arc_points < 1) return path;
  Polyline out;
  out.push_back(path.front());
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d& p = path[i];
    const Eigen::Vector3d to_prev = path[i - 1] - p, to_next = path[i + 1] - p;
    const double lp = to_prev.norm(), ln = to_next.norm();
    const Eigen::Vector3d a = to_prev / lp, b = to_next / ln;
    const double cos_theta = std::clamp(a.dot(b), -1.0, 1.0);
    const double theta = std::acos(cos_theta);  // interior angle at the corner
    if (theta > kPi - 1e-6) {                    // straight: keep the point
      out.push_back(p);
      continue;
    }
    double tangent = radius / std::tan(0.5 * theta);
    tangent = std::min(tangent, 0.5 * std::min(lp, ln));
    const double r_eff = tangent * std::tan(0.5 * theta);
    const Eigen::Vector3d t1 = p + tangent * a, t2 = p + tangent * b;
    const Eigen::Vector3d centre = p + (a + b).normalized() * (r_eff / std::sin(0.5 * theta));
    const Eigen::Vector3d v1 = t1 - centre, v2 = t2 - centre;
    const double phi = kPi - theta;
    for (int k = 0; k <= arc_points; ++k) {
      const double s = static_cast<double>(k) / arc_points;
      out.push_back(centre + (std::sin((1.0 - s) * phi) * v1 + std::sin(s * phi) * v2) / std::sin(phi));
    }
  }
  out.push_back(path.back());
  return out;
}

Profile arc(const Eigen::Vector2d& centre, double radius, double a0, double a1, int count) {
  if (count < 1) throw std::invalid_argument("arc: count must be >= 1, got " + std::to_string(count));
  Profile out;
  for (int i = 0; i <= count; ++i) {
    const double a = a0 + (a1 - a0) * i / count;
    out.emplace_back(centre.x() + radius * std::cos(a), centre.y() + radius * std::sin(a));
  }
  return out;
}

cloud::TriangleMesh transformed(const cloud::TriangleMesh& mesh, const Pose& a_T_b) {
  cloud::TriangleMesh out = mesh;
  for (auto& p : out.vertices) p = a_T_b * p;
  return out;
}

cloud::TriangleMesh flipped(const cloud::TriangleMesh& mesh) {
  cloud::TriangleMesh out = mesh;
  for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

Profile simplify(const Profile& p, double tol, const std::vector<int>& always) { return simplify_any(p, tol, always); }
Polyline simplify(const Polyline& p, double tol, const std::vector<int>& always) { return simplify_any(p, tol, always); }

}  // namespace basin::objects

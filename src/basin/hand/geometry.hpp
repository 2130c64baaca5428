// basin/hand/geometry.hpp — distances between points and the posed hand's links.
//
// For the contact models (paper Sec. IV.A, Eq. 14: a_ij, the point of link L_i's surface
// closest to feature p_j) and for the collision expert (how deep a cloud enters the hand).
//
// Everything is analytic on the primitives of hand_model.hpp (box, sphere, cylinder):
// exact, branch-light and fast. Conventions:
//   * signed distance: distance from the point to the shape's surface, negative inside;
//   * the closest point lies on the surface (also for points inside);
//   * the normal is the outward unit normal of the surface at the closest point (for a
//     point outside it equals (p − closest)/|p − closest|; inside, it is the normal of the
//     nearest face); at a box edge or corner it is the direction from the surface to p.
//   * A link with several shapes is their union: its signed distance is the minimum over
//     its shapes (exact outside the union; inside it is −(depth inside the deepest
//     shape), a lower bound of the true depth where shapes overlap). For penetration the
//     depth of a point in a link is max over the link's shapes of (−signed distance).
//   * Points are in the world frame; the hand is posed by the last forward_kinematics on
//     `data`. The queries refresh data's posed shapes (update_geometry) when stale.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/hand/hand_model.hpp"
#include "basin/hand/kinematics.hpp"

namespace basin::hand {

struct SurfacePoint {
  double signed_distance = std::numeric_limits<double>::infinity();  ///< m, < 0 inside
  Eigen::Vector3d point = Eigen::Vector3d::Zero();                   ///< closest surface point
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();                 ///< outward unit normal there
};

/// Closest surface point of one shape, everything in the shape's own frame.
SurfacePoint closest_point_on_shape(const Shape& shape, const Eigen::Vector3d& p_shape);

/// Closest point of link `link`'s surface to world point p. Throws std::invalid_argument
/// if the link index is out of range or the link has no collision geometry.
SurfacePoint closest_point_on_link(const HandModel& model, HandData& data, int link,
                                   const Eigen::Vector3d& world_p);

/// Batched over a cloud: out[i] = closest_point_on_link(..., world_points[i]).
void closest_points_on_link(const HandModel& model, HandData& data, int link,
                            const std::vector<Eigen::Vector3d>& world_points,
                            std::vector<SurfacePoint>& out);

/// Signed distance from p to the whole hand (minimum over every link with geometry), and
/// the link attaining it (−1 if the hand has no geometry).
double signed_distance_to_hand(const HandModel& model, HandData& data,
                               const Eigen::Vector3d& world_p, int* nearest_link = nullptr);

/// A uniform grid over a fixed cloud (an object seen once), built once and reused for many
/// hand poses. Owns a copy of the points, sorted by cell; cells are cubes of `cell_size`
/// (grown automatically if the cloud's bounds would need more than 2^22 cells).
/// Immutable after construction; share it between threads.
class PointGrid {
 public:
  /// Throws std::invalid_argument for a non-positive cell size or a non-finite point
  /// (naming its index).
  explicit PointGrid(const std::vector<Eigen::Vector3d>& points, double cell_size = 0.01);

  std::size_t size() const { return points_.size(); }
  double cell_size() const { return cell_; }
  /// Calls f(point, original_index) for every point in a cell overlapping [lo, hi]
  /// (a superset of the points inside the box).
  template <typename F>
  void for_each_near(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F&& f) const;
  /// Runs of cells along z: for every column (x, y) of cells overlapping [lo, hi], calls
  /// narrow(first_centre, step, k0, k1) with the world centre of the column's first cell,
  /// the step between cell centres along z (the cell size) and k0 = 0, k1 = the column's
  /// last cell offset; narrow may raise k0 and lower k1 (returning false skips the column);
  /// then f(points, original_indices, count) gets the points of cells k0..k1, contiguous.
  /// Every point of a cell lies within cell_reach() of its centre.
  template <typename Narrow, typename F>
  void for_each_run_near(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Narrow&& narrow, F&& f) const;
  /// A bound on the distance from a cell's centre to any of its points (half the cell's
  /// diagonal, rounded up).
  double cell_reach() const { return cell_ * 0.8660254037844387 * (1.0 + 1e-9); }
  /// Whether [lo, hi] meets the grid's bounds (false for an empty grid).
  bool overlaps(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;

 private:
  bool cell_range(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Eigen::Vector3i& c0,
                  Eigen::Vector3i& c1) const;

  double cell_ = 0.01;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::vector<int> cell_start_;          ///< size cells + 1 (CSR over sorted points)
  std::vector<Eigen::Vector3d> points_;  ///< sorted by cell
  std::vector<int> index_;               ///< original index of points_[k]
};

/// The deepest penetration of a cloud into the posed hand.
struct Penetration {
  double depth = 0.0;  ///< m, ≥ 0; 0 when no point is inside any link
  int point = -1;      ///< index of the deepest point, −1 if none penetrates
  int link = -1;       ///< the link it is deepest in
};

/// Greatest penetration depth of any point into any link with geometry (links listed in
/// `links`, or all when empty). Culls with the hand's and each shape's world bounding box.
/// Non-finite points never penetrate.
Penetration max_penetration(const HandModel& model, HandData& data,
                            const std::vector<Eigen::Vector3d>& world_points,
                            const std::vector<int>& links = {});
/// Same over a PointGrid: only the grid cells under each shape's bounding box are visited.
Penetration max_penetration(const HandModel& model, HandData& data, const PointGrid& grid,
                            const std::vector<int>& links = {});

// --- export ------------------------------------------------------------------------------

/// A triangle mesh (counter-clockwise seen from outside), world frame.
struct HandMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> triangle_link;  ///< link of each triangle
};

/// The posed hand's collision geometry as triangles (boxes exactly; cylinders and spheres
/// as polyhedra with `segments` divisions around, inscribed).
HandMesh collision_mesh(const HandModel& model, HandData& data, int segments = 24);

/// Writes an ASCII PLY (opens in MeshLab), atomically. Throws basin::FileError.
void save_ply(const std::string& path, const HandMesh& mesh);

// --- template bodies ---------------------------------------------------------------------

template <typename F>
void PointGrid::for_each_near(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F&& f) const {
  Eigen::Vector3i c0, c1;
  if (!cell_range(lo, hi, c0, c1)) return;
  for (int ix = c0.x(); ix <= c1.x(); ++ix) {
    for (int iy = c0.y(); iy <= c1.y(); ++iy) {
      const int row = (ix * dims_.y() + iy) * dims_.z();
      const int begin = cell_start_[static_cast<std::size_t>(row + c0.z())];
      const int end = cell_start_[static_cast<std::size_t>(row + c1.z() + 1)];
      for (int k = begin; k < end; ++k)
        f(points_[static_cast<std::size_t>(k)], index_[static_cast<std::size_t>(k)]);
    }
  }
}

template <typename Narrow, typename F>
void PointGrid::for_each_run_near(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, Narrow&& narrow,
                                  F&& f) const {
  Eigen::Vector3i c0, c1;
  if (!cell_range(lo, hi, c0, c1)) return;
  for (int ix = c0.x(); ix <= c1.x(); ++ix) {
    for (int iy = c0.y(); iy <= c1.y(); ++iy) {
      const int row = (ix * dims_.y() + iy) * dims_.z() + c0.z();
      if (cell_start_[static_cast<std::size_t>(row)] == cell_start_[static_cast<std::size_t>(row + c1.z() - c0.z() + 1)])
        continue;  // no point in this column's cells
      const Eigen::Vector3d first = origin_ + cell_ * Eigen::Vector3d(ix + 0.5, iy + 0.5, c0.z() + 0.5);
      int k0 = 0, k1 = c1.z() - c0.z();
      if (!narrow(first, cell_, k0, k1) || k0 > k1) continue;
      const int begin = cell_start_[static_cast<std::size_t>(row + k0)];
      const int end = cell_start_[static_cast<std::size_t>(row + k1 + 1)];
      if (begin < end) f(&points_[static_cast<std::size_t>(begin)], &index_[static_cast<std::size_t>(begin)], end - begin);
    }
  }
}

}  // namespace basin::hand

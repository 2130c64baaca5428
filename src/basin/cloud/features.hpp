// basin/cloud/features.hpp — surface features of a point cloud (paper Section III.B).
//
// For each query point p (every point, or one per voxel, see below) the neighbours
// N(p) = { q : |q − p| ≤ radius } (p included) give:
//
// 1. A PCA normal: the eigenvector of the smallest eigenvalue of the covariance of N(p)
//    about its centroid, oriented towards the cloud's viewpoint (n·(viewpoint − p) ≥ 0).
// 2. A local quadric. In the frame (u, v, n) at p (u, v any orthonormal tangent basis)
//    each neighbour has coordinates (x, y, z) = ((q − p)·u, (q − p)·v, (q − p)·n), and a
//    least-squares fit gives
//        z = a x² + b xy + c y² + d x + e y + f.
//    The linear terms let the fitted surface tilt away from the PCA plane (which leans at
//    the edge of a one-sided neighbourhood) and f lets it pass off p (depth noise).
// 3. The curvatures of that surface at (0, 0): with the first fundamental form
//    I = [[1 + d², de], [de, 1 + e²]] and the second II = [[2a, b], [b, 2c]]/√(1 + d² + e²)
//    (w.r.t. the fitted normal m = (n − d u − e v)/√(1 + d² + e²), on the same side as n),
//    the principal curvatures κ solve II w = κ I w, and w maps to the tangent direction
//    w₁(u + d n) + w₂(v + e n).
//
// Conventions (read these before using a feature):
// * Sign: k = −κ. A surface that bends AWAY from its normal is CONVEX and has k > 0. Since
//   normals point towards the camera, i.e. out of the object, the outside of a sphere of
//   radius r has k1 = k2 = +1/r, the inside of a bowl of radius R has k1 = k2 = −1/R,
//   a plane (0, 0), a cylinder of radius r seen from outside (1/r, 0), a saddle (+, −).
//   Units 1/m. k1 ≥ k2 always.
// * Normal: the fitted normal m, unless m faces away from the viewpoint (possible only at
//   grazing views), then the PCA normal n. Either way normal·(viewpoint − p) ≥ 0.
// * Frame: the feature's pose has position p (the measured point, not the fitted one) and
//   the rotation whose columns are x = t1 (the k1 direction), y = normal × t1 (the k2
//   direction), z = normal — a right-handed frame, object_T_feature. The descriptor
//   r = (k1, k2).
// * A principal direction has no sign: t1 and −t1 are equally valid (the frame is defined
//   up to a half turn about the normal). basin fixes it deterministically: the component
//   of t1 of largest magnitude in the cloud's frame is made positive. Nothing downstream
//   may rely on the choice; half_turn() gives the other frame, and ObjectModelOptions can
//   symmetrise a model over both. At umbilic points (k1 ≈ k2: spheres, planes) t1 is
//   determined only by noise.
//
// Neighbourhood size. With fewer than `min_neighbours` neighbours (at least 6 are needed
// for the six coefficients) a point gets no feature; so does a degenerate neighbourhood
// (collinear points).
//
// Accuracy. The quadric fit is unbiased for quadric surfaces; for a sphere of radius r the
// neglected quartic term biases the mean curvature by about ρ²/(4 r²) relative (ρ = radius):
// +6 % for r = 3 cm at ρ = 15 mm. Depth noise σ adds a random error of order σ/ρ²/√|N|,
// and, since k1 is the larger of two noisy eigenvalues, pushes k1 up and k2 down where the
// true ones are equal. Measured on single-view grid clouds (2 mm spacing, σ = 0.5 mm,
// ρ = 15 mm; tests/cloud/test_features.cpp), median |error| in 1/m:
//   sphere r = 3 cm (33.3, 33.3): k1 2.8, k2 1.4   cylinder r = 4 cm (25, 0): 1.1, 1.0
//   plane (0, 0): 1.3, 1.2                         saddle R = 5 cm (20, −20): 0.6, 0.9
// A smaller radius is noisier (ρ = 10 mm: ~5 /m on a plane), a larger one more biased on
// tight curvature; Gaussian weights and 3rd/4th-order jets were tried and were no better
// at ρ = 15 mm (4th order was 3–4× noisier).
//
// Voxel downsampling (voxel > 0). Space is cut into cubes of side `voxel` aligned at the
// origin; in each occupied cube the point nearest the cube's centroid of points is kept as
// a query point. Neighbourhoods are still taken from the full cloud, so downsampling
// changes only which points get features (about area/voxel² of them), not their accuracy.
//
// The neighbour search is a kd-tree (PCL's KdTreeFLANN, exact radius search). Work is
// single-threaded; features are returned in the order of the query points (the cloud's
// order, or voxel order), so results are deterministic.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "basin/cloud/mesh.hpp"
#include "basin/density/kde.hpp"

namespace basin::cloud {

struct FeatureOptions {
  double radius = 0.015;   ///< neighbourhood radius ρ, metres (> 0)
  double voxel = 0.0;      ///< query-point voxel size, metres; 0 = every point
  int min_neighbours = 10; ///< fewer neighbours (p included) → no feature; ≥ 6

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Everything estimated at one query point.
struct SurfacePoint {
  std::size_t index = 0;                               ///< the point's index in the cloud
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< the measured point p
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();   ///< unit, towards the viewpoint
  Eigen::Vector3d k1_direction = Eigen::Vector3d::UnitX();  ///< unit tangent t1
  Eigen::Vector3d k2_direction = Eigen::Vector3d::UnitY();  ///< normal × t1
  double k1 = 0.0;                                     ///< 1/m, k1 ≥ k2, convex > 0
  double k2 = 0.0;                                     ///< 1/m
  int neighbours = 0;                                  ///< |N(p)|, p included
  double fit_rms = 0.0;                                ///< rms residual of the quadric, m

  /// The feature (Eq. 11): pose (p, frame [t1, normal × t1, normal]), r = (k1, k2).
  density::Feature feature() const;
};

/// Surface points of `cloud` (see the header comment). Throws std::invalid_argument for bad
/// options or a cloud with fewer than kMinCloudPoints points (the message names the count)
/// or a non-finite point.
std::vector<SurfacePoint> compute_surface_points(const PointCloud& cloud, const FeatureOptions& options = {});

/// The features (Eq. 11) of compute_surface_points, in the same order.
std::vector<density::Feature> compute_features(const PointCloud& cloud, const FeatureOptions& options = {});

/// A copy of `cloud` with `normals` set for every point: the PCA normal over the radius
/// neighbourhood, oriented towards the viewpoint (no quadric fit; points with fewer than
/// options.min_neighbours neighbours get the direction towards the viewpoint).
PointCloud with_normals(const PointCloud& cloud, const FeatureOptions& options = {});

/// Indices of the voxel query points (see the header comment), ascending by voxel key.
std::vector<std::size_t> voxel_query_points(const std::vector<Eigen::Vector3d>& points, double voxel);

/// A voxel size giving about `target_count` query points (to pick K_O): bisection on the
/// voxel size between 10 µm and the cloud's bounding-box diagonal, 40 steps, returning the
/// size whose count is closest to the target. 0 when the cloud has at most target_count
/// points (no downsampling needed). Throws std::invalid_argument if target_count < 1.
double voxel_size_for_count(const std::vector<Eigen::Vector3d>& points, std::size_t target_count);

/// The same feature with its frame turned by half a turn about the normal (t1 → −t1,
/// t2 → −t2): the other, equally valid, frame of an unsigned principal direction.
density::Feature half_turn(const density::Feature& feature);

}  // namespace basin::cloud

// Surface features: PCA normals, quadric-fit principal curvatures and frames (Section III.B).
#include "basin/cloud/features.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "basin/cloud/io_detail.h"

namespace basin::cloud {
namespace {

void check_cloud(const PointCloud& cloud, const char* who) {
  if (cloud.points.size() < kMinCloudPoints)
    throw std::invalid_argument(std::string(who) + ": the cloud has " + std::to_string(cloud.points.size()) +
                                " points, fewer than the minimum " + std::to_string(kMinCloudPoints));
  for (std::size_t i = 0; i < cloud.points.size(); ++i)
    if (!cloud.points[i].allFinite())
      throw std::invalid_argument(std::string(who) + ": point " + std::to_string(i) + " is not finite");
  if (!cloud.viewpoint.allFinite()) throw std::invalid_argument(std::string(who) + ": the viewpoint is not finite");
}

/// Exact radius search over a cloud (PCL's FLANN kd-tree on float copies of the points).
class NeighbourIndex {
 public:
  explicit NeighbourIndex(const std::vector<Eigen::Vector3d>& points) : cloud_(new pcl::PointCloud<pcl::PointXYZ>) {
    cloud_->points.reserve(points.size());
    for (const Eigen::Vector3d& p : points)
      cloud_->points.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    cloud_->width = static_cast<std::uint32_t>(points.size());
    cloud_->height = 1;
    cloud_->is_dense = true;
    tree_.setSortedResults(false);
    tree_.setInputCloud(cloud_);
  }
  /// Indices of the points within `radius` of point `i` (i included), ascending.
  void within(std::size_t i, double radius, pcl::Indices& indices) {
    tree_.radiusSearch(cloud_->points[i], radius, indices, distances_);
    std::sort(indices.begin(), indices.end());  // a fixed order: sums do not depend on FLANN's
  }

 private:
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud_;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree_;
  std::vector<float> distances_;
};

struct Pca {
  Eigen::Vector3d normal;  ///< unit, not yet oriented
  bool ok = false;
};

Pca pca_normal(const std::vector<Eigen::Vector3d>& points, const pcl::Indices& indices) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto j : indices) centroid += points[j];
  centroid /= static_cast<double>(indices.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto j : indices) {
    const Eigen::Vector3d d = points[j] - centroid;
    covariance.noalias() += d * d.transpose();
  }
  Pca out;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  if (solver.info() != Eigen::Success) return out;
  const Eigen::Vector3d lambda = solver.eigenvalues();  // ascending
  if (!(lambda[1] > 1e-12 * lambda[2]) || !(lambda[2] > 0.0)) return out;  // collinear or one point
  out.normal = solver.eigenvectors().col(0).normalized();
  out.ok = out.normal.allFinite();
  return out;
}

/// The fixed sign of an unsigned direction: its largest-magnitude component positive.
Eigen::Vector3d canonical_sign(const Eigen::Vector3d& t) {
  Eigen::Index k = 0;
  t.cwiseAbs().maxCoeff(&k);
  return t[k] < 0.0 ? Eigen::Vector3d(-t) : t;
}

bool estimate(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& viewpoint, std::size_t i,
              const pcl::Indices& indices, double radius, SurfacePoint& out) {
  const Eigen::Vector3d& p = points[i];
  const Pca pca = pca_normal(points, indices);
  if (!pca.ok) return false;
  const Eigen::Vector3d to_view = viewpoint - p;
  const Eigen::Vector3d n = pca.normal.dot(to_view) < 0.0 ? Eigen::Vector3d(-pca.normal) : pca.normal;
  const Eigen::Vector3d u = n.unitOrthogonal();
  const Eigen::Vector3d v = n.cross(u);

  // Least squares z = a x² + b xy + c y² + d x + e y + f with x, y scaled by 1/ρ.
  Eigen::Matrix<double, 6, 6> normal_matrix = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> rhs = Eigen::Matrix<double, 6, 1>::Zero();
  double zz = 0.0;
  const double inv_radius = 1.0 / radius;
  for (const auto j : indices) {
    const Eigen::Vector3d d = points[j] - p;
    const double x = d.dot(u) * inv_radius, y = d.dot(v) * inv_radius, z = d.dot(n);
    Eigen::Matrix<double, 6, 1> phi;
    phi << x * x, x * y, y * y, x, y, 1.0;
    normal_matrix.selfadjointView<Eigen::Lower>().rankUpdate(phi);
    rhs += phi * z;
    zz += z * z;
  }
  const Eigen::Matrix<double, 6, 6> full = normal_matrix.selfadjointView<Eigen::Lower>();
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(full);
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return false;
  const Eigen::Matrix<double, 6, 1> beta = ldlt.solve(rhs);
  if (!beta.allFinite()) return false;
  const double a = beta[0] * inv_radius * inv_radius, b = beta[1] * inv_radius * inv_radius,
               c = beta[2] * inv_radius * inv_radius, d = beta[3] * inv_radius, e = beta[4] * inv_radius;

  // Curvatures of the graph at (0, 0): II w = κ I w.
  const double w = std::sqrt(1.0 + d * d + e * e);
  Eigen::Matrix2d first, second;
  first << 1.0 + d * d, d * e, d * e, 1.0 + e * e;
  second << 2.0 * a, b, b, 2.0 * c;
  second /= w;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> curvature(second, first);
  if (curvature.info() != Eigen::Success) return false;
  const Eigen::Vector2d kappa = curvature.eigenvalues();  // ascending: k1 = −κ_min
  const Eigen::Vector2d w1 = curvature.eigenvectors().col(0);

  const Eigen::Vector3d fitted = (n - d * u - e * v) / w;
  const Eigen::Vector3d normal = fitted.dot(to_view) >= 0.0 ? fitted : n;
  Eigen::Vector3d t1 = w1.x() * (u + d * n) + w1.y() * (v + e * n);
  t1 -= t1.dot(normal) * normal;
  if (!(t1.norm() > 1e-12)) return false;
  t1 = canonical_sign(t1.normalized());

  out.index = i;
  out.position = p;
  out.normal = normal;
  out.k1_direction = t1;
  out.k2_direction = normal.cross(t1);
  out.k1 = -kappa[0];
  out.k2 = -kappa[1];
  out.neighbours = static_cast<int>(indices.size());
  out.fit_rms = std::sqrt(std::max(0.0, zz - beta.dot(rhs)) / static_cast<double>(indices.size()));
  return std::isfinite(out.k1) && std::isfinite(out.k2);
}

}  // namespace

void FeatureOptions::validate() const {
  if (!(radius > 0.0 && std::isfinite(radius)))
    throw std::invalid_argument("FeatureOptions: radius must be positive, got " + detail::format_double(radius));
  if (!(voxel >= 0.0 && std::isfinite(voxel)))
    throw std::invalid_argument("FeatureOptions: voxel must be >= 0, got " + detail::format_double(voxel));
  if (min_neighbours < 6)
    throw std::invalid_argument("FeatureOptions: min_neighbours must be >= 6 (six quadric coefficients), got " +
                                std::to_string(min_neighbours));
}

density::Feature SurfacePoint::feature() const {  // x = (v, r), v = (p, q): Eq. 11
  Eigen::Matrix3d frame;
  frame.col(0) = k1_direction;
  frame.col(1) = k2_direction;
  frame.col(2) = normal;
  density::Feature f;
  f.pose = Pose(position, Eigen::Quaterniond(frame).normalized());
  f.r = Eigen::Vector2d(k1, k2);
  return f;
}

std::vector<std::size_t> voxel_query_points(const std::vector<Eigen::Vector3d>& points, double voxel) {
  if (!(voxel > 0.0 && std::isfinite(voxel)))
    throw std::invalid_argument("voxel_query_points: voxel must be positive, got " + detail::format_double(voxel));
  using Key = std::array<std::int64_t, 3>;
  std::vector<std::pair<Key, std::size_t>> keyed(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    Key key;
    for (int k = 0; k < 3; ++k) {
      const double cell = std::floor(points[i][k] / voxel);
      if (!(std::abs(cell) < 4.0e18)) throw std::invalid_argument("voxel_query_points: a point is too far out for the voxel size");
      key[k] = static_cast<std::int64_t>(cell);
    }
    keyed[i] = {key, i};
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::size_t> chosen;
  for (std::size_t begin = 0; begin < keyed.size();) {
    std::size_t end = begin;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    while (end < keyed.size() && keyed[end].first == keyed[begin].first) centroid += points[keyed[end++].second];
    centroid /= static_cast<double>(end - begin);
    std::size_t best = keyed[begin].second;
    double best_distance = (points[best] - centroid).squaredNorm();
    for (std::size_t k = begin + 1; k < end; ++k) {
      const double distance = (points[keyed[k].second] - centroid).squaredNorm();
      if (distance < best_distance) best = keyed[k].second, best_distance = distance;
    }
    chosen.push_back(best);
    begin = end;
  }
  return chosen;
}

double voxel_size_for_count(const std::vector<Eigen::Vector3d>& points, std::size_t target_count) {
  if (target_count < 1) throw std::invalid_argument("voxel_size_for_count: target_count must be >= 1");
  if (points.size() <= target_count) return 0.0;
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const Eigen::Vector3d& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  double small = 1e-5, large = std::max(2e-5, (hi - lo).norm());  // count(small) large, count(large) small
  double best = large;
  std::size_t best_miss = static_cast<std::size_t>(-1);
  for (int step = 0; step < 40; ++step) {
    const double middle = std::sqrt(small * large);  // geometric: the count scales like 1/voxel²
    const std::size_t count = voxel_query_points(points, middle).size();
    const std::size_t miss = count > target_count ? count - target_count : target_count - count;
    if (miss < best_miss) best = middle, best_miss = miss;
    if (count == target_count) break;
    (count > target_count ? small : large) = middle;
  }
  return best;
}

std::vector<SurfacePoint> compute_surface_points(const PointCloud& cloud, const FeatureOptions& options) {
  options.validate();
  check_cloud(cloud, "compute_features");
  std::vector<std::size_t> queries;
  if (options.voxel > 0.0) {
    queries = voxel_query_points(cloud.points, options.voxel);
  } else {
    queries.resize(cloud.points.size());
    std::iota(queries.begin(), queries.end(), std::size_t{0});
  }
  NeighbourIndex index(cloud.points);
  pcl::Indices neighbours;
  std::vector<SurfacePoint> out;
  out.reserve(queries.size());
  SurfacePoint point;
  for (const std::size_t i : queries) {
    index.within(i, options.radius, neighbours);
    if (static_cast<int>(neighbours.size()) < options.min_neighbours) continue;
    if (estimate(cloud.points, cloud.viewpoint, i, neighbours, options.radius, point)) out.push_back(point);
  }
  return out;
}

std::vector<density::Feature> compute_features(const PointCloud& cloud, const FeatureOptions& options) {
  const std::vector<SurfacePoint> points = compute_surface_points(cloud, options);
  std::vector<density::Feature> features;
  features.reserve(points.size());
  for (const SurfacePoint& p : points) features.push_back(p.feature());
  return features;
}

PointCloud with_normals(const PointCloud& cloud, const FeatureOptions& options) {
  options.validate();
  check_cloud(cloud, "with_normals");
  NeighbourIndex index(cloud.points);
  pcl::Indices neighbours;
  PointCloud out = cloud;
  out.normals.resize(cloud.points.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3d to_view = cloud.viewpoint - cloud.points[i];
    Eigen::Vector3d n = to_view.norm() > 0.0 ? Eigen::Vector3d(to_view.normalized()) : Eigen::Vector3d::UnitZ();
    index.within(i, options.radius, neighbours);
    if (static_cast<int>(neighbours.size()) >= options.min_neighbours) {
      const Pca pca = pca_normal(cloud.points, neighbours);
      if (pca.ok) n = pca.normal.dot(to_view) < 0.0 ? Eigen::Vector3d(-pca.normal) : pca.normal;
    }
    out.normals[i] = n;
  }
  return out;
}

density::Feature half_turn(const density::Feature& feature) {
  density::Feature out = feature;
  // Right-multiplying by a half turn about the frame's z axis flips its x and y columns.
  out.pose.rotation = (feature.pose.rotation * Eigen::Quaterniond(0.0, 0.0, 0.0, 1.0)).normalized();
  return out;
}

}  // namespace basin::cloud

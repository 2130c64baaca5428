// basin/cloud/mesh.hpp — triangle meshes and point clouds, the geometry every stage shares.
//
// Units are metres. Triangles index `vertices` and are wound counter-clockwise when seen
// from outside (their normal (b − a) × (c − a) points out of the solid). Thin-walled
// objects (a bowl, a mug) are closed solids with a wall thickness, so inside and outside
// stay defined.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace basin::cloud {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  double surface_area() const;
  /// Axis-aligned bounds; both zero for an empty mesh.
  Eigen::Vector3d min_corner() const;
  Eigen::Vector3d max_corner() const;
  /// Appends another mesh (indices offset).
  void append(const TriangleMesh& other);
};

/// Reads an OBJ, STL (ASCII or binary) or PLY mesh; lengths are multiplied by `scale`.
/// Throws basin::FileError naming the file and the bad value (missing, empty, malformed,
/// NaN or infinite coordinates, out-of-range indices).
TriangleMesh load_mesh(const std::string& path, double scale = 1.0);
/// Writes OBJ, STL or PLY by the extension; atomic (temporary file + rename).
void save_mesh(const std::string& path, const TriangleMesh& mesh);

/// A point cloud as one sensor saw it. Normals are empty until features are computed.
struct PointCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;          ///< optional, unit, towards the viewpoint
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  ///< camera position, world frame
};

}  // namespace basin::cloud

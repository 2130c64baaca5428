// basin/cloud/mesh.hpp — triangle meshes and point clouds, the geometry every stage shares.
//
// Units are metres. Triangles index `vertices` and are wound counter-clockwise when seen
// from outside (their normal (b − a) × (c − a) points out of the solid). Thin-walled
// objects (a bowl, a mug) are closed solids with a wall thickness, so inside and outside
// stay defined.
//
// File formats
//   Meshes (load_mesh / save_mesh, chosen by the lower-case extension):
//   * .obj — `v x y z [w]` and `f i j k ...` lines. Polygons are fan-triangulated
//     (i j k, i k l, ...); indices are 1-based, negative ones count back from the last
//     vertex defined so far; `i/t/n` and `i//n` forms keep only i. vt, vn, usemtl,
//     mtllib, o, g, s, l and any other statements are ignored. Written with the shortest
//     digits that read back exactly: a save/load round trip is exact.
//   * .stl — ASCII or binary (80-byte header, uint32 count, 50 bytes per triangle).
//     A file is binary when its size is 84 + 50·count, or when it does not start with
//     "solid". STL stores every triangle's corners separately: corners with bit-identical
//     coordinates are merged into one vertex. Written binary (float32: a round trip
//     rounds coordinates to float).
//   * .ply — ascii, binary_little_endian or binary_big_endian; element `vertex` with
//     properties x, y, z (any scalar type), element `face` with a list property
//     `vertex_indices` (or `vertex_index`); other elements and properties are skipped.
//     Written binary_little_endian with double coordinates and int32 indices: exact.
//   Clouds (load_cloud / save_cloud):
//   * .pcd — read with PCL (ascii, binary and binary_compressed; any numeric type for
//     x, y, z and normal_x, normal_y, normal_z), after basin has checked the header's
//     counts against the file size. The viewpoint is the translation of the VIEWPOINT
//     header line, parsed at double precision. While PCL reads, its console verbosity (a
//     process-wide setting) is lowered so that its messages do not reach stderr. Written
//     binary with float64 fields: a round trip is exact.
//   * .ply — as for meshes; vertex properties x, y, z and optional nx, ny, nz; faces, if
//     any, are ignored. The viewpoint is stored as a header line
//     `comment viewpoint <x> <y> <z>` (exact digits). Written
//     binary_little_endian with doubles (exact) or, with binary = false, ascii with the
//     shortest digits that read back exactly (also exact).
//   A file without a viewpoint gives viewpoint (0, 0, 0) (PCL's default origin too), and
//   normals are oriented towards it: give clouds from elsewhere their camera position.
//
// Errors: every bad file throws basin::FileError whose message names the file and the
// offending value, with a line number for text formats, e.g.
//   "mug.obj: line 12: vertex index 9 out of range (8 vertices)".
// Bad files are: missing, unreadable, empty, truncated (binary data shorter than its
// header declares), malformed (unparsable numbers, a face with fewer than 3 vertices,
// unknown PLY types, ...), NaN or infinite coordinates, out-of-range indices, a mesh with
// no triangles, a cloud with fewer than the requested minimum number of points. An
// organised PCD cloud (HEIGHT > 1) may hold NaN points for pixels with no return: those
// are dropped; in an unorganised cloud a non-finite coordinate is an error.
#pragma once

#include <cstddef>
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
/// NaN or infinite coordinates, out-of-range indices, no triangles), and
/// std::invalid_argument if `scale` is not finite and positive.
TriangleMesh load_mesh(const std::string& path, double scale = 1.0);
/// Writes OBJ, STL or PLY by the extension; atomic (temporary file + rename). Throws
/// FileError for an unknown extension or an unwritable path, std::invalid_argument for a
/// mesh with an index out of range or a non-finite vertex.
void save_mesh(const std::string& path, const TriangleMesh& mesh);

/// A point cloud as one sensor saw it. Normals are empty until features are computed.
struct PointCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;          ///< optional, unit, towards the viewpoint
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  ///< camera position, world frame
};

/// The fewest points a cloud must have for surface features (compute_features) and the
/// default minimum for load_cloud.
inline constexpr std::size_t kMinCloudPoints = 10;

/// Reads a PCD or PLY cloud (see the format notes above). Normals are read when the file
/// has them (all three components), else left empty. Throws FileError naming the file
/// for a bad file, including one with fewer than `min_points` points ("3 points, fewer
/// than the minimum 10"); min_points = 0 accepts an empty cloud.
PointCloud load_cloud(const std::string& path, std::size_t min_points = kMinCloudPoints);
/// Writes a PCD or PLY cloud by the extension, atomically; binary by default (exact round
/// trip; PLY ascii with binary = false is exact too, PCD is always binary). Normals are
/// written when cloud.normals has one per point. Throws FileError for an unknown
/// extension or an unwritable path, std::invalid_argument if normals are present but
/// their count differs from the points'.
void save_cloud(const std::string& path, const PointCloud& cloud, bool binary = true);

}  // namespace basin::cloud

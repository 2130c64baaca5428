// basin/cloud/io_detail.h — internal (a .h, so not installed): the PLY reader and writer
// shared by mesh and cloud I/O, and small text helpers (exact number formatting, parsing).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace basin::cloud::detail {

/// What a PLY file holds that basin uses.
struct PlyContent {
  std::vector<Eigen::Vector3d> vertices;  ///< element vertex, properties x, y, z
  std::vector<Eigen::Vector3d> normals;   ///< nx, ny, nz when all three exist, else empty
  std::vector<std::int64_t> face_indices; ///< concatenated faces (unchecked indices)
  std::vector<std::size_t> face_offsets;  ///< face f is [offsets[f], offsets[f + 1])
  std::vector<std::string> comments;      ///< text after "comment "
};

/// Parses `content` (the whole file) as PLY; throws FileError(path, ...) on any defect.
/// Coordinates are checked finite; faces are read only when `want_faces`.
PlyContent read_ply(const std::string& path, const std::string& content, bool want_faces);

/// Writes a PLY: vertices, optional normals (empty or one per vertex), optional triangles.
void write_ply(std::ostream& out, const std::vector<Eigen::Vector3d>& vertices,
               const std::vector<Eigen::Vector3d>& normals, const std::vector<Eigen::Vector3i>& triangles,
               const std::vector<std::string>& comments, bool binary);

/// Shortest decimal text that reads back as exactly `value` (std::to_chars).
std::string format_double(double value);
/// Parses a whole token as a double (locale-independent, a leading '+' allowed).
bool parse_double(std::string_view token, double& value);
/// Splits on blanks (space, tab, CR, vertical tab, form feed).
std::vector<std::string_view> split_blanks(std::string_view line);

}  // namespace basin::cloud::detail

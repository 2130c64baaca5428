// Triangle meshes: geometry helpers and OBJ / STL / PLY reading and writing.
#include "basin/cloud/mesh.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include <Eigen/Geometry>

#include "basin/cloud/io_detail.h"
#include "basin/core/error.hpp"
#include "basin/core/io.hpp"

namespace basin::cloud {

// ---------------------------------------------------------------------------------------
// TriangleMesh

double TriangleMesh::surface_area() const {
  double area = 0.0;
  const int n = static_cast<int>(vertices.size());
  for (const Eigen::Vector3i& t : triangles) {
    if (t.minCoeff() < 0 || t.maxCoeff() >= n) throw std::invalid_argument("TriangleMesh: triangle index out of range");
    area += 0.5 * (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).norm();
  }
  return area;
}

Eigen::Vector3d TriangleMesh::min_corner() const {
  if (vertices.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = vertices.front();
  for (const Eigen::Vector3d& v : vertices) lo = lo.cwiseMin(v);
  return lo;
}

Eigen::Vector3d TriangleMesh::max_corner() const {
  if (vertices.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = vertices.front();
  for (const Eigen::Vector3d& v : vertices) hi = hi.cwiseMax(v);
  return hi;
}

void TriangleMesh::append(const TriangleMesh& other) {
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const Eigen::Vector3i& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(offset));
}

// ---------------------------------------------------------------------------------------
// Text helpers (shared with cloud_io.cpp through io_detail.h)

namespace detail {

std::string format_double(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

bool parse_double(std::string_view token, double& value) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto result = std::from_chars(token.data(), token.data() + token.size(), value);
  return result.ec == std::errc() && result.ptr == token.data() + token.size();
}

std::vector<std::string_view> split_blanks(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  while (i < line.size()) {
    while (i < line.size() && blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !blank(line[i])) ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

}  // namespace detail

namespace {

using detail::format_double;
using detail::parse_double;
using detail::split_blanks;

std::string quoted(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string text(token.substr(0, kMax));
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return "'" + text + (token.size() > kMax ? "...'" : "'");
}

std::string at_line(std::size_t line) { return "line " + std::to_string(line) + ": "; }

/// Calls f(line_number, line) for each line (without the newline).
template <typename F>
void for_each_line(const std::string& content, F&& f) {
  std::size_t line_number = 0, start = 0;
  while (start < content.size()) {
    std::size_t end = content.find('\n', start);
    if (end == std::string::npos) end = content.size();
    ++line_number;
    f(line_number, std::string_view(content).substr(start, end - start));
    start = end + 1;
  }
}

bool all_blank(const std::string& content) {
  return std::all_of(content.begin(), content.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

void check_text(const std::string& path, const std::string& content) {
  const std::size_t nul = content.find('\0');
  if (nul != std::string::npos)
    throw FileError(path, "binary data (a NUL byte at offset " + std::to_string(nul) + ") in a text file");
}

double parse_coordinate(const std::string& path, std::size_t line, std::string_view token, const char* what) {
  double value = 0.0;
  if (!parse_double(token, value)) throw FileError(path, at_line(line) + "bad " + what + " " + quoted(token));
  if (!std::isfinite(value)) throw FileError(path, at_line(line) + what + " " + quoted(token) + " is not finite");
  return value;
}

// ---------------------------------------------------------------------------------------
// OBJ

TriangleMesh read_obj(const std::string& path, const std::string& content) {
  check_text(path, content);
  TriangleMesh mesh;
  struct PendingCheck {
    std::size_t line;
    long long index;  // as written in the file (1-based, positive)
  };
  std::vector<PendingCheck> forward;  // positive indices, checked once all vertices are known
  std::vector<int> polygon;
  for_each_line(content, [&](std::size_t line, std::string_view text) {
    const std::size_t hash = text.find('#');
    if (hash != std::string_view::npos) text = text.substr(0, hash);
    const std::vector<std::string_view> tokens = split_blanks(text);
    if (tokens.empty()) return;
    if (tokens[0] == "v") {
      if (tokens.size() < 4)
        throw FileError(path, at_line(line) + "a vertex needs 3 coordinates, found " + std::to_string(tokens.size() - 1));
      Eigen::Vector3d v;
      for (int k = 0; k < 3; ++k) v[k] = parse_coordinate(path, line, tokens[k + 1], "vertex coordinate");
      mesh.vertices.push_back(v);
    } else if (tokens[0] == "f") {
      if (tokens.size() < 4)
        throw FileError(path, at_line(line) + "a face needs at least 3 vertices, found " + std::to_string(tokens.size() - 1));
      polygon.clear();
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        std::string_view index_text = tokens[k].substr(0, tokens[k].find('/'));
        long long index = 0;
        const auto result = std::from_chars(index_text.data(), index_text.data() + index_text.size(), index);
        if (index_text.empty() || result.ec != std::errc() || result.ptr != index_text.data() + index_text.size())
          throw FileError(path, at_line(line) + "bad vertex index " + quoted(tokens[k]));
        const long long defined = static_cast<long long>(mesh.vertices.size());
        long long zero_based = 0;
        if (index == 0) {
          throw FileError(path, at_line(line) + "vertex index 0 is invalid (OBJ indices start at 1)");
        } else if (index < 0) {
          zero_based = defined + index;
          if (zero_based < 0)
            throw FileError(path, at_line(line) + "vertex index " + std::to_string(index) + " out of range (" +
                                      std::to_string(defined) + " vertices)");
        } else {
          if (index > std::numeric_limits<int>::max())
            throw FileError(path, at_line(line) + "vertex index " + std::to_string(index) + " out of range");
          zero_based = index - 1;
          if (zero_based >= defined) forward.push_back({line, index});
        }
        polygon.push_back(static_cast<int>(zero_based));
      }
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k)  // fan triangulation
        mesh.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
    }
    // vt, vn, vp, usemtl, mtllib, o, g, s, l, p and anything else: ignored.
  });
  for (const PendingCheck& check : forward)
    if (check.index > static_cast<long long>(mesh.vertices.size()))
      throw FileError(path, at_line(check.line) + "vertex index " + std::to_string(check.index) + " out of range (" +
                                std::to_string(mesh.vertices.size()) + " vertices)");
  return mesh;
}

void write_obj(std::ostream& out, const TriangleMesh& mesh) {
  out << "# basin mesh: " << mesh.vertices.size() << " vertices, " << mesh.triangles.size() << " triangles\n";
  for (const Eigen::Vector3d& v : mesh.vertices)
    out << "v " << format_double(v.x()) << ' ' << format_double(v.y()) << ' ' << format_double(v.z()) << '\n';
  for (const Eigen::Vector3i& t : mesh.triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}

// ---------------------------------------------------------------------------------------
// STL

/// Merges corners with identical coordinates.
class VertexWelder {
 public:
  explicit VertexWelder(TriangleMesh& mesh) : mesh_(mesh) {}
  int add(const Eigen::Vector3d& v) {
    const Key key{v.x(), v.y(), v.z()};
    const auto [it, inserted] = index_.try_emplace(key, static_cast<int>(mesh_.vertices.size()));
    if (inserted) mesh_.vertices.push_back(v);
    return it->second;
  }

 private:
  using Key = std::array<double, 3>;
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::size_t h = 0;
      for (double d : k) {
        if (d == 0.0) d = 0.0;  // −0 and +0 alike
        std::uint64_t bits;
        std::memcpy(&bits, &d, sizeof(bits));
        h = h * 0x9E3779B97F4A7C15ull + (bits ^ (bits >> 29));
      }
      return h;
    }
  };
  TriangleMesh& mesh_;
  std::unordered_map<Key, int, Hash> index_;
};

bool starts_with_solid(const std::string& content) {
  std::size_t i = 0;
  while (i < content.size() && std::isspace(static_cast<unsigned char>(content[i]))) ++i;
  return content.compare(i, 5, "solid") == 0;
}

TriangleMesh read_stl_ascii(const std::string& path, const std::string& content) {
  check_text(path, content);
  TriangleMesh mesh;
  VertexWelder welder(mesh);
  std::vector<int> corners;
  bool in_facet = false;
  std::size_t facet_line = 0;
  for_each_line(content, [&](std::size_t line, std::string_view text) {
    const std::vector<std::string_view> tokens = split_blanks(text);
    if (tokens.empty()) return;
    const std::string_view key = tokens[0];
    if (key == "facet") {
      if (in_facet) throw FileError(path, at_line(line) + "'facet' inside a facet (missing 'endfacet')");
      in_facet = true;
      facet_line = line;
      corners.clear();
    } else if (key == "vertex") {
      if (!in_facet) throw FileError(path, at_line(line) + "'vertex' outside a facet");
      if (tokens.size() != 4)
        throw FileError(path, at_line(line) + "a vertex needs 3 coordinates, found " + std::to_string(tokens.size() - 1));
      Eigen::Vector3d v;
      for (int k = 0; k < 3; ++k) v[k] = parse_coordinate(path, line, tokens[k + 1], "vertex coordinate");
      corners.push_back(welder.add(v));
    } else if (key == "endfacet") {
      if (!in_facet) throw FileError(path, at_line(line) + "'endfacet' without 'facet'");
      if (corners.size() < 3)
        throw FileError(path, at_line(facet_line) + "a facet needs 3 vertices, found " + std::to_string(corners.size()));
      for (std::size_t k = 1; k + 1 < corners.size(); ++k) mesh.triangles.emplace_back(corners[0], corners[k], corners[k + 1]);
      in_facet = false;
    } else if (key == "solid" || key == "endsolid" || key == "outer" || key == "endloop") {
      // structure only
    } else {
      throw FileError(path, at_line(line) + "unexpected " + quoted(key) + " in an ASCII STL");
    }
  });
  if (in_facet) throw FileError(path, at_line(facet_line) + "facet not closed (truncated file?)");
  return mesh;
}

TriangleMesh read_stl_binary(const std::string& path, const std::string& content) {
  constexpr std::size_t kHeader = 84, kRecord = 50;
  if (content.size() < kHeader)
    throw FileError(path, "truncated binary STL: " + std::to_string(content.size()) + " bytes, the header alone needs 84");
  std::uint32_t count = 0;
  std::memcpy(&count, content.data() + 80, 4);  // little-endian on every platform basin targets
  const std::uint64_t expected = kHeader + kRecord * static_cast<std::uint64_t>(count);
  if (content.size() < expected)
    throw FileError(path, "truncated binary STL: the header declares " + std::to_string(count) + " triangles (" +
                              std::to_string(expected) + " bytes), the file has " + std::to_string(content.size()) +
                              " bytes");
  TriangleMesh mesh;
  VertexWelder welder(mesh);
  mesh.triangles.reserve(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    const char* record = content.data() + kHeader + kRecord * t;
    Eigen::Vector3i triangle;
    for (int c = 0; c < 3; ++c) {
      float xyz[3];
      std::memcpy(xyz, record + 12 + 12 * c, 12);
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(xyz[k]))
          throw FileError(path, "triangle " + std::to_string(t) + ": vertex coordinate " + format_double(xyz[k]) +
                                    " is not finite");
      triangle[c] = welder.add(Eigen::Vector3d(xyz[0], xyz[1], xyz[2]));
    }
    mesh.triangles.push_back(triangle);
  }
  return mesh;
}

TriangleMesh read_stl(const std::string& path, const std::string& content) {
  if (content.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, content.data() + 80, 4);
    if (content.size() == 84 + 50 * static_cast<std::uint64_t>(count)) return read_stl_binary(path, content);
  }
  if (starts_with_solid(content)) return read_stl_ascii(path, content);
  return read_stl_binary(path, content);
}

void write_stl(std::ostream& out, const TriangleMesh& mesh) {
  char header[80] = {};
  std::strncpy(header, "basin binary STL", sizeof(header) - 1);
  out.write(header, sizeof(header));
  const std::uint32_t count = static_cast<std::uint32_t>(mesh.triangles.size());
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() > 0) n.normalize();
    float record[12];
    for (int k = 0; k < 3; ++k) {
      record[k] = static_cast<float>(n[k]);
      record[3 + k] = static_cast<float>(a[k]);
      record[6 + k] = static_cast<float>(b[k]);
      record[9 + k] = static_cast<float>(c[k]);
    }
    out.write(reinterpret_cast<const char*>(record), sizeof(record));
    const std::uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), 2);
  }
}

// ---------------------------------------------------------------------------------------
// PLY mesh

TriangleMesh read_ply_mesh(const std::string& path, const std::string& content) {
  detail::PlyContent ply = detail::read_ply(path, content, /*want_faces=*/true);
  TriangleMesh mesh;
  mesh.vertices = std::move(ply.vertices);
  const long long n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t f = 0; f + 1 < ply.face_offsets.size(); ++f) {
    const std::size_t begin = ply.face_offsets[f], end = ply.face_offsets[f + 1];
    if (end - begin < 3)
      throw FileError(path, "face " + std::to_string(f) + ": a face needs at least 3 vertices, found " +
                                std::to_string(end - begin));
    for (std::size_t k = begin; k < end; ++k)
      if (ply.face_indices[k] < 0 || ply.face_indices[k] >= n)
        throw FileError(path, "face " + std::to_string(f) + ": vertex index " + std::to_string(ply.face_indices[k]) +
                                  " out of range (" + std::to_string(n) + " vertices)");
    for (std::size_t k = begin + 1; k + 1 < end; ++k)
      mesh.triangles.emplace_back(static_cast<int>(ply.face_indices[begin]), static_cast<int>(ply.face_indices[k]),
                                  static_cast<int>(ply.face_indices[k + 1]));
  }
  return mesh;
}

void check_mesh_for_writing(const std::string& path, const TriangleMesh& mesh) {
  const long long n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!mesh.vertices[i].allFinite())
      throw std::invalid_argument("save_mesh(" + path + "): vertex " + std::to_string(i) + " is not finite");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] < 0 || mesh.triangles[t][k] >= n)
        throw std::invalid_argument("save_mesh(" + path + "): triangle " + std::to_string(t) + " has vertex index " +
                                    std::to_string(mesh.triangles[t][k]) + " out of range (" + std::to_string(n) +
                                    " vertices)");
}

}  // namespace

// ---------------------------------------------------------------------------------------
// load_mesh / save_mesh

TriangleMesh load_mesh(const std::string& path, double scale) {
  if (!(std::isfinite(scale) && scale > 0.0))
    throw std::invalid_argument("load_mesh: scale must be finite and positive, got " + format_double(scale));
  const std::string extension = file_extension(path);
  if (extension != ".obj" && extension != ".stl" && extension != ".ply")
    throw FileError(path, "unsupported mesh format '" + extension + "' (use .obj, .stl or .ply)");
  const std::string content = read_file(path);
  if (content.empty()) throw FileError(path, "empty file");
  if (extension != ".stl" && all_blank(content)) throw FileError(path, "empty file (only blanks)");
  TriangleMesh mesh;
  if (extension == ".obj")
    mesh = read_obj(path, content);
  else if (extension == ".stl")
    mesh = read_stl(path, content);
  else
    mesh = read_ply_mesh(path, content);
  if (mesh.triangles.empty())
    throw FileError(path, "no triangles (" + std::to_string(mesh.vertices.size()) + " vertices, 0 faces)");
  if (scale != 1.0)
    for (Eigen::Vector3d& v : mesh.vertices) {
      v *= scale;
      if (!v.allFinite()) throw FileError(path, "a vertex overflows when scaled by " + format_double(scale));
    }
  return mesh;
}

void save_mesh(const std::string& path, const TriangleMesh& mesh) {
  const std::string extension = file_extension(path);
  if (extension != ".obj" && extension != ".stl" && extension != ".ply")
    throw FileError(path, "unsupported mesh format '" + extension + "' (use .obj, .stl or .ply)");
  check_mesh_for_writing(path, mesh);
  write_file_atomic(path, [&](std::ostream& out) {
    if (extension == ".obj")
      write_obj(out, mesh);
    else if (extension == ".stl")
      write_stl(out, mesh);
    else
      detail::write_ply(out, mesh.vertices, {}, mesh.triangles, {"basin mesh"}, /*binary=*/true);
  });
}

}  // namespace basin::cloud

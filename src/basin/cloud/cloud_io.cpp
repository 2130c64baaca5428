// Point-cloud files: PCD (read through PCL's reader; written here, binary float64) and PLY.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include "basin/cloud/mesh.hpp"
#include "basin/cloud/io_detail.h"
#include "basin/core/error.hpp"
#include "basin/core/io.hpp"

namespace basin::cloud {
namespace {

using detail::format_double;
using detail::parse_double;
using detail::split_blanks;

/// What basin checks in a PCD header before PCL allocates anything from it.
struct PcdHeader {
  std::uint64_t width = 0, height = 0, points = 0;
  bool have_points = false;
  std::uint64_t point_step = 0;
  std::string data;  // ascii | binary | binary_compressed
  std::size_t data_start = 0;
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();
};

bool parse_count(std::string_view token, std::uint64_t& value) {
  double d = 0.0;
  if (!parse_double(token, d) || !(d >= 0) || d != std::floor(d) || d > 9.0e15) return false;
  value = static_cast<std::uint64_t>(d);
  return true;
}

PcdHeader scan_pcd_header(const std::string& path, const std::string& content) {
  PcdHeader header;
  std::vector<std::uint64_t> sizes, counts;
  std::size_t pos = 0, line_number = 0;
  bool have_data = false;
  while (pos < content.size() && !have_data) {
    std::size_t end = content.find('\n', pos);
    if (end == std::string::npos) end = content.size();
    const std::string_view line = std::string_view(content).substr(pos, end - pos);
    pos = std::min(end + 1, content.size());
    ++line_number;
    const std::vector<std::string_view> tokens = split_blanks(line);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    const std::string at = "line " + std::to_string(line_number) + ": ";
    const std::string_view key = tokens[0];
    const auto counts_of = [&](std::vector<std::uint64_t>& out) {
      out.clear();
      for (std::size_t k = 1; k < tokens.size(); ++k) {
        std::uint64_t v = 0;
        if (!parse_count(tokens[k], v) || v == 0 || v > 1u << 20)
          throw FileError(path, at + "bad " + std::string(key) + " value '" + std::string(tokens[k]) + "'");
        out.push_back(v);
      }
    };
    if (key == "SIZE") {
      counts_of(sizes);
    } else if (key == "COUNT") {
      counts_of(counts);
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      std::uint64_t v = 0;
      if (tokens.size() != 2 || !parse_count(tokens[1], v))
        throw FileError(path, at + "bad " + std::string(key) + " line '" + std::string(line.substr(0, 60)) + "'");
      (key == "WIDTH" ? header.width : key == "HEIGHT" ? header.height : header.points) = v;
      if (key == "POINTS") header.have_points = true;
    } else if (key == "VIEWPOINT") {
      if (tokens.size() != 8) throw FileError(path, at + "VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
      for (int k = 0; k < 3; ++k)
        if (!parse_double(tokens[k + 1], header.viewpoint[k]) || !std::isfinite(header.viewpoint[k]))
          throw FileError(path, at + "bad VIEWPOINT value '" + std::string(tokens[k + 1]) + "'");
    } else if (key == "DATA") {
      if (tokens.size() != 2) throw FileError(path, at + "DATA needs one of ascii, binary, binary_compressed");
      header.data = std::string(tokens[1]);
      have_data = true;
    }
  }
  if (!have_data) {
    if (content.compare(0, 3, "ply") == 0) throw FileError(path, "a PLY file named .pcd");
    throw FileError(path, "not a PCD file, or a truncated header (no DATA line)");
  }
  if (header.data != "ascii" && header.data != "binary" && header.data != "binary_compressed")
    throw FileError(path, "unknown PCD DATA type '" + header.data + "'");
  if (sizes.empty()) throw FileError(path, "PCD header has no SIZE line");
  if (counts.empty()) counts.assign(sizes.size(), 1);
  if (counts.size() != sizes.size())
    throw FileError(path, "PCD header has " + std::to_string(sizes.size()) + " SIZE values but " +
                              std::to_string(counts.size()) + " COUNT values");
  for (std::size_t k = 0; k < sizes.size(); ++k) header.point_step += sizes[k] * counts[k];
  if (!header.have_points) header.points = header.width * header.height;
  if (header.width * header.height != header.points)
    throw FileError(path, "PCD header: WIDTH × HEIGHT = " + std::to_string(header.width) + " × " +
                              std::to_string(header.height) + " differs from POINTS " + std::to_string(header.points));
  header.data_start = pos;
  return header;
}

/// Value of field `f` of point `i`, converted to double.
double field_value(const pcl::PCLPointCloud2& cloud, const pcl::PCLPointField& f, std::size_t i) {
  const std::uint8_t* p = cloud.data.data() + i * cloud.point_step + f.offset;
  switch (f.datatype) {
    case pcl::PCLPointField::INT8: { std::int8_t v; std::memcpy(&v, p, 1); return v; }
    case pcl::PCLPointField::UINT8: { std::uint8_t v; std::memcpy(&v, p, 1); return v; }
    case pcl::PCLPointField::INT16: { std::int16_t v; std::memcpy(&v, p, 2); return v; }
    case pcl::PCLPointField::UINT16: { std::uint16_t v; std::memcpy(&v, p, 2); return v; }
    case pcl::PCLPointField::INT32: { std::int32_t v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::UINT32: { std::uint32_t v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::FLOAT32: { float v; std::memcpy(&v, p, 4); return v; }
    case pcl::PCLPointField::FLOAT64: { double v; std::memcpy(&v, p, 8); return v; }
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

/// Keeps PCL's reader quiet while it runs (its errors become basin's FileError instead).
class QuietPcl {
 public:
  QuietPcl() : saved_(pcl::console::getVerbosityLevel()) { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(saved_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL saved_;
};

/// The data section's size against the header's, before PCL allocates anything from it.
void check_pcd_data_size(const std::string& path, const std::string& content, const PcdHeader& header) {
  const std::uint64_t remaining = content.size() - header.data_start;
  const std::uint64_t body = header.point_step * header.points;
  if (header.data == "binary" && body > remaining)
    throw FileError(path, "truncated PCD: " + std::to_string(header.points) + " points of " +
                              std::to_string(header.point_step) + " bytes need " + std::to_string(body) +
                              " bytes of data, the file has " + std::to_string(remaining));
  if (header.data == "ascii" && header.points > remaining)
    throw FileError(path, "truncated PCD: " + std::to_string(header.points) + " points declared, only " +
                              std::to_string(remaining) + " bytes of data");
  if (header.data == "binary_compressed") {
    if (remaining < 8) throw FileError(path, "truncated PCD: no compressed block sizes");
    std::uint32_t sizes[2];
    std::memcpy(sizes, content.data() + header.data_start, 8);
    if (sizes[0] > remaining - 8)
      throw FileError(path, "truncated PCD: compressed block of " + std::to_string(sizes[0]) + " bytes, the file has " +
                                std::to_string(remaining - 8));
    if (sizes[1] != body)
      throw FileError(path, "corrupt PCD: uncompressed size " + std::to_string(sizes[1]) + " differs from " +
                                std::to_string(body) + " (points × point size)");
    if (body > 128 * (static_cast<std::uint64_t>(sizes[0]) + 16))
      throw FileError(path, "corrupt PCD: implausible compression ratio");
  }
}

/// The whole file through PCL's reader (header, then ascii, binary or compressed body).
pcl::PCLPointCloud2 read_with_pcl(const std::string& path, const std::string& content) {
  pcl::PCLPointCloud2 cloud2;
  QuietPcl quiet;
  pcl::PCDReader reader;
  std::istringstream stream(content);
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  if (reader.readHeader(stream, cloud2, origin, orientation, version, data_type, data_idx) < 0)
    throw FileError(path, "malformed PCD header");
  int status = 0;
  if (cloud2.width * cloud2.height > 0) {
    if (data_type == 0) {
      stream.clear();
      stream.seekg(data_idx);
      status = reader.readBodyASCII(stream, cloud2, version);
    } else {
      status = reader.readBodyBinary(reinterpret_cast<const unsigned char*>(content.data()), cloud2, version,
                                     data_type == 2, data_idx);
    }
  }
  if (status < 0) throw FileError(path, "malformed or truncated PCD data");
  return cloud2;
}

/// basin's cloud from PCL's fields: x, y, z required, normals kept only when all are finite;
/// an organised cloud's non-finite points are pixels with no return and are skipped.
PointCloud cloud_from_fields(const std::string& path, const pcl::PCLPointCloud2& cloud2, std::size_t n,
                             const Eigen::Vector3d& viewpoint) {
  const auto find = [&](const char* name) -> const pcl::PCLPointField* {
    for (const pcl::PCLPointField& f : cloud2.fields)
      if (f.name == name) return &f;
    return nullptr;
  };
  const pcl::PCLPointField* fx = find("x");
  const pcl::PCLPointField* fy = find("y");
  const pcl::PCLPointField* fz = find("z");
  if (!fx || !fy || !fz) throw FileError(path, "the PCD has no x, y, z fields");
  const pcl::PCLPointField* fnx = find("normal_x");
  const pcl::PCLPointField* fny = find("normal_y");
  const pcl::PCLPointField* fnz = find("normal_z");
  const bool with_normals = fnx && fny && fnz;
  const bool organised = cloud2.height > 1;

  PointCloud cloud;
  cloud.viewpoint = viewpoint;
  cloud.points.reserve(n);
  bool normals_ok = with_normals;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p(field_value(cloud2, *fx, i), field_value(cloud2, *fy, i), field_value(cloud2, *fz, i));
    if (!p.allFinite()) {
      if (organised) continue;  // a pixel with no return
      throw FileError(path, "point " + std::to_string(i) + " (" + format_double(p.x()) + ", " + format_double(p.y()) +
                                ", " + format_double(p.z()) + ") is not finite");
    }
    cloud.points.push_back(p);
    if (with_normals) {
      const Eigen::Vector3d m(field_value(cloud2, *fnx, i), field_value(cloud2, *fny, i), field_value(cloud2, *fnz, i));
      if (!m.allFinite()) normals_ok = false;
      cloud.normals.push_back(m);
    }
  }
  if (!normals_ok) cloud.normals.clear();
  return cloud;
}

PointCloud read_pcd(const std::string& path, const std::string& content) {
  const PcdHeader header = scan_pcd_header(path, content);
  check_pcd_data_size(path, content, header);
  const pcl::PCLPointCloud2 cloud2 = read_with_pcl(path, content);
  const std::size_t n = static_cast<std::size_t>(cloud2.width) * cloud2.height;
  if (cloud2.data.size() < n * cloud2.point_step) throw FileError(path, "truncated PCD data");
  return cloud_from_fields(path, cloud2, n, header.viewpoint);
}

PointCloud read_ply_cloud(const std::string& path, const std::string& content) {
  detail::PlyContent ply = detail::read_ply(path, content, /*want_faces=*/false);
  PointCloud cloud;
  cloud.points = std::move(ply.vertices);
  cloud.normals = std::move(ply.normals);
  for (const Eigen::Vector3d& m : cloud.normals)
    if (!m.allFinite()) {
      cloud.normals.clear();
      break;
    }
  for (const std::string& comment : ply.comments) {
    const std::vector<std::string_view> tokens = split_blanks(comment);
    if (tokens.empty() || tokens[0] != "viewpoint") continue;
    if (tokens.size() != 4) throw FileError(path, "the viewpoint comment needs 3 numbers: '" + comment + "'");
    for (int k = 0; k < 3; ++k)
      if (!parse_double(tokens[k + 1], cloud.viewpoint[k]) || !std::isfinite(cloud.viewpoint[k]))
        throw FileError(path, "bad viewpoint value '" + std::string(tokens[k + 1]) + "'");
  }
  return cloud;
}

template <typename T>
void put_le(std::string& buffer, T value) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  if (first != 1) std::reverse(bytes, bytes + sizeof(T));
  buffer.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

void write_pcd(std::ostream& out, const PointCloud& cloud) {
  const bool with_normals = !cloud.normals.empty();
  const std::size_t n = cloud.points.size();
  std::string header = "# .PCD v0.7 - Point Cloud Data file format (written by basin)\nVERSION 0.7\n";
  header += with_normals ? "FIELDS x y z normal_x normal_y normal_z\nSIZE 8 8 8 8 8 8\nTYPE F F F F F F\nCOUNT 1 1 1 1 1 1\n"
                         : "FIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\n";
  header += "WIDTH " + std::to_string(n) + "\nHEIGHT 1\n";
  header += "VIEWPOINT " + format_double(cloud.viewpoint.x()) + " " + format_double(cloud.viewpoint.y()) + " " +
            format_double(cloud.viewpoint.z()) + " 1 0 0 0\n";
  header += "POINTS " + std::to_string(n) + "\nDATA binary\n";
  std::string body;
  body.reserve(n * (with_normals ? 48 : 24));
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) put_le<double>(body, cloud.points[i][k]);
    if (with_normals)
      for (int k = 0; k < 3; ++k) put_le<double>(body, cloud.normals[i][k]);
  }
  out << header;
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
}

}  // namespace

PointCloud load_cloud(const std::string& path, std::size_t min_points) {
  const std::string extension = file_extension(path);
  if (extension != ".pcd" && extension != ".ply")
    throw FileError(path, "unsupported cloud format '" + extension + "' (use .pcd or .ply)");
  const std::string content = read_file(path);
  if (content.empty()) throw FileError(path, "empty file");
  PointCloud cloud = extension == ".pcd" ? read_pcd(path, content) : read_ply_cloud(path, content);
  if (cloud.points.size() < min_points)
    throw FileError(path, std::to_string(cloud.points.size()) + " points, fewer than the minimum " +
                              std::to_string(min_points));
  return cloud;
}

void save_cloud(const std::string& path, const PointCloud& cloud, bool binary) {
  const std::string extension = file_extension(path);
  if (extension != ".pcd" && extension != ".ply")
    throw FileError(path, "unsupported cloud format '" + extension + "' (use .pcd or .ply)");
  if (!cloud.normals.empty() && cloud.normals.size() != cloud.points.size())
    throw std::invalid_argument("save_cloud(" + path + "): " + std::to_string(cloud.normals.size()) + " normals for " +
                                std::to_string(cloud.points.size()) + " points");
  write_file_atomic(path, [&](std::ostream& out) {
    if (extension == ".pcd") {
      write_pcd(out, cloud);
    } else {
      const std::string viewpoint = "viewpoint " + format_double(cloud.viewpoint.x()) + " " +
                                    format_double(cloud.viewpoint.y()) + " " + format_double(cloud.viewpoint.z());
      detail::write_ply(out, cloud.points, cloud.normals, {}, {"basin point cloud", viewpoint}, binary);
    }
  });
}

}  // namespace basin::cloud

// The PLY reader and writer (ascii, binary_little_endian, binary_big_endian).
#include "basin/cloud/io_detail.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <ostream>

#include "basin/core/error.hpp"

namespace basin::cloud::detail {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool parse_type(std::string_view name, PlyType& type) {
  if (name == "char" || name == "int8") type = PlyType::kInt8;
  else if (name == "uchar" || name == "uint8") type = PlyType::kUint8;
  else if (name == "short" || name == "int16") type = PlyType::kInt16;
  else if (name == "ushort" || name == "uint16") type = PlyType::kUint16;
  else if (name == "int" || name == "int32") type = PlyType::kInt32;
  else if (name == "uint" || name == "uint32") type = PlyType::kUint32;
  else if (name == "float" || name == "float32") type = PlyType::kFloat32;
  else if (name == "double" || name == "float64") type = PlyType::kFloat64;
  else return false;
  return true;
}

std::size_t type_size(PlyType type) {
  switch (type) {
    case PlyType::kInt8: case PlyType::kUint8: return 1;
    case PlyType::kInt16: case PlyType::kUint16: return 2;
    case PlyType::kInt32: case PlyType::kUint32: case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
  }
  return 0;
}

bool is_integer_type(PlyType type) { return type != PlyType::kFloat32 && type != PlyType::kFloat64; }

struct Property {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

enum class Format { kAscii, kLittle, kBig };

bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// Sequential reader over the data section, ascii or binary, with bounds checks.
class DataReader {
 public:
  DataReader(const std::string& path, const std::string& content, std::size_t start, Format format)
      : path_(path), data_(content), pos_(start), format_(format),
        swap_(format != Format::kAscii && ((format == Format::kLittle) != host_is_little_endian())) {}

  void set_context(const std::string* element, std::uint64_t index) {
    element_ = element;
    index_ = index;
  }

  double read(PlyType type) { return format_ == Format::kAscii ? read_ascii(type) : read_binary(type); }

  /// Whether `count` more values of `type` can still fit (binary), to refuse absurd lists.
  bool can_hold(std::uint64_t count, PlyType type) const {
    if (format_ == Format::kAscii) return count <= data_.size() - std::min(pos_, data_.size());
    return count <= (data_.size() - std::min(pos_, data_.size())) / type_size(type);
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw FileError(path_, "element '" + *element_ + "' " + std::to_string(index_) + ": " + what);
  }

 private:
  double read_binary(PlyType type) {
    const std::size_t size = type_size(type);
    if (pos_ + size > data_.size()) fail("truncated data (the file ends inside this element)");
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + pos_, size);
    pos_ += size;
    if (swap_) std::reverse(bytes, bytes + size);
    switch (type) {
      case PlyType::kInt8: { std::int8_t v; std::memcpy(&v, bytes, 1); return v; }
      case PlyType::kUint8: { std::uint8_t v; std::memcpy(&v, bytes, 1); return v; }
      case PlyType::kInt16: { std::int16_t v; std::memcpy(&v, bytes, 2); return v; }
      case PlyType::kUint16: { std::uint16_t v; std::memcpy(&v, bytes, 2); return v; }
      case PlyType::kInt32: { std::int32_t v; std::memcpy(&v, bytes, 4); return v; }
      case PlyType::kUint32: { std::uint32_t v; std::memcpy(&v, bytes, 4); return v; }
      case PlyType::kFloat32: { float v; std::memcpy(&v, bytes, 4); return v; }
      case PlyType::kFloat64: { double v; std::memcpy(&v, bytes, 8); return v; }
    }
    return 0.0;
  }

  double read_ascii(PlyType type) {
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; };
    while (pos_ < data_.size() && blank(data_[pos_])) ++pos_;
    if (pos_ >= data_.size()) fail("unexpected end of data (truncated file?)");
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !blank(data_[pos_])) ++pos_;
    const std::string_view token(data_.data() + start, pos_ - start);
    double value = 0.0;
    if (!parse_double(token, value)) fail("bad number '" + std::string(token.substr(0, 40)) + "'");
    if (is_integer_type(type) && std::isfinite(value) && value != std::floor(value))
      fail("'" + std::string(token) + "' is not an integer");
    return value;
  }

  const std::string& path_;
  const std::string& data_;
  std::size_t pos_;
  Format format_;
  bool swap_;
  const std::string* element_ = nullptr;
  std::uint64_t index_ = 0;
};

template <typename T>
void put(std::string& buffer, T value, bool swap) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (swap) std::reverse(bytes, bytes + sizeof(T));
  buffer.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

}  // namespace

PlyContent read_ply(const std::string& path, const std::string& content, bool want_faces) {
  // --- header
  std::size_t pos = 0;
  std::size_t line_number = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= content.size()) return false;
    std::size_t end = content.find('\n', pos);
    if (end == std::string::npos) end = content.size();
    line = std::string_view(content).substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = std::min(end + 1, content.size());
    ++line_number;
    return true;
  };
  auto at = [&](const std::string& what) { return "line " + std::to_string(line_number) + ": " + what; };

  std::string_view line;
  if (!next_line(line) || line != "ply") throw FileError(path, "not a PLY file (it does not start with 'ply')");
  Format format = Format::kAscii;
  bool have_format = false, have_end = false;
  std::vector<Element> elements;
  PlyContent out;
  while (next_line(line)) {
    const std::vector<std::string_view> tokens = split_blanks(line);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "format") {
      if (tokens.size() < 2) throw FileError(path, at("format line without a format"));
      if (tokens[1] == "ascii") format = Format::kAscii;
      else if (tokens[1] == "binary_little_endian") format = Format::kLittle;
      else if (tokens[1] == "binary_big_endian") format = Format::kBig;
      else throw FileError(path, at("unknown PLY format '" + std::string(tokens[1]) + "'"));
      have_format = true;
    } else if (key == "comment" || key == "obj_info") {
      if (key == "comment") {
        std::string_view text = line.substr(line.find("comment") + 7);
        while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
        out.comments.emplace_back(text);
      }
    } else if (key == "element") {
      if (tokens.size() != 3) throw FileError(path, at("an element line needs a name and a count"));
      Element element;
      element.name = std::string(tokens[1]);
      const auto result = std::from_chars(tokens[2].data(), tokens[2].data() + tokens[2].size(), element.count);
      if (result.ec != std::errc() || result.ptr != tokens[2].data() + tokens[2].size())
        throw FileError(path, at("bad element count '" + std::string(tokens[2]) + "'"));
      elements.push_back(std::move(element));
    } else if (key == "property") {
      if (elements.empty()) throw FileError(path, at("a property before any element"));
      Property property;
      if (tokens.size() >= 2 && tokens[1] == "list") {
        if (tokens.size() != 5) throw FileError(path, at("a list property needs a count type, a value type and a name"));
        property.is_list = true;
        if (!parse_type(tokens[2], property.count_type) || !is_integer_type(property.count_type))
          throw FileError(path, at("bad list count type '" + std::string(tokens[2]) + "'"));
        if (!parse_type(tokens[3], property.type)) throw FileError(path, at("unknown type '" + std::string(tokens[3]) + "'"));
        property.name = std::string(tokens[4]);
      } else {
        if (tokens.size() != 3) throw FileError(path, at("a property needs a type and a name"));
        if (!parse_type(tokens[1], property.type)) throw FileError(path, at("unknown type '" + std::string(tokens[1]) + "'"));
        property.name = std::string(tokens[2]);
      }
      elements.back().properties.push_back(std::move(property));
    } else if (key == "end_header") {
      have_end = true;
      break;
    } else {
      throw FileError(path, at("unknown header keyword '" + std::string(key.substr(0, 40)) + "'"));
    }
  }
  if (!have_end) throw FileError(path, "truncated PLY header (no 'end_header')");
  if (!have_format) throw FileError(path, "PLY header has no 'format' line");

  const auto vertex_element = std::find_if(elements.begin(), elements.end(), [](const Element& e) { return e.name == "vertex"; });
  if (vertex_element == elements.end()) throw FileError(path, "no 'vertex' element");
  int ix = -1, iy = -1, iz = -1, inx = -1, iny = -1, inz = -1;
  for (std::size_t k = 0; k < vertex_element->properties.size(); ++k) {
    const Property& p = vertex_element->properties[k];
    if (p.is_list) continue;
    const int index = static_cast<int>(k);
    if (p.name == "x") ix = index;
    if (p.name == "y") iy = index;
    if (p.name == "z") iz = index;
    if (p.name == "nx") inx = index;
    if (p.name == "ny") iny = index;
    if (p.name == "nz") inz = index;
  }
  if (ix < 0 || iy < 0 || iz < 0) throw FileError(path, "the 'vertex' element lacks one of the properties x, y, z");
  const bool have_normals = inx >= 0 && iny >= 0 && inz >= 0;

  // --- data
  DataReader reader(path, content, pos, format);
  std::vector<double> values;
  for (const Element& element : elements) {
    const bool is_vertex = &element == &*vertex_element;
    int face_list = -1;
    if (element.name == "face" && want_faces) {
      for (std::size_t k = 0; k < element.properties.size(); ++k)
        if (element.properties[k].is_list &&
            (element.properties[k].name == "vertex_indices" || element.properties[k].name == "vertex_index"))
          face_list = static_cast<int>(k);
      if (face_list < 0 && element.count > 0)
        throw FileError(path, "the 'face' element has no list property 'vertex_indices'");
    }
    const std::size_t cap = content.size() / 2 + 1;  // never reserve more than the file could hold
    if (is_vertex) {
      out.vertices.reserve(std::min<std::uint64_t>(element.count, cap));
      if (have_normals) out.normals.reserve(std::min<std::uint64_t>(element.count, cap));
    }
    if (face_list >= 0) {
      out.face_offsets.reserve(std::min<std::uint64_t>(element.count, cap) + 1);
      out.face_offsets.push_back(0);
    }
    values.resize(element.properties.size());
    for (std::uint64_t i = 0; i < element.count; ++i) {
      reader.set_context(&element.name, i);
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const Property& p = element.properties[k];
        if (!p.is_list) {
          values[k] = reader.read(p.type);
          continue;
        }
        const double count_value = reader.read(p.count_type);
        if (!(count_value >= 0) || count_value > static_cast<double>(std::numeric_limits<std::uint32_t>::max()))
          reader.fail("bad list length " + format_double(count_value));
        const std::uint64_t count = static_cast<std::uint64_t>(count_value);
        if (!reader.can_hold(count, p.type))
          reader.fail("truncated data (a list of " + std::to_string(count) + " values runs past the end of the file)");
        for (std::uint64_t c = 0; c < count; ++c) {
          const double v = reader.read(p.type);
          if (static_cast<int>(k) == face_list) {
            if (!std::isfinite(v) || std::abs(v) > 9.0e15) reader.fail("bad vertex index " + format_double(v));
            out.face_indices.push_back(static_cast<std::int64_t>(v));
          }
        }
      }
      if (is_vertex) {
        const Eigen::Vector3d v(values[ix], values[iy], values[iz]);
        if (!v.allFinite())
          reader.fail("vertex coordinate (" + format_double(v.x()) + ", " + format_double(v.y()) + ", " +
                      format_double(v.z()) + ") is not finite");
        out.vertices.push_back(v);
        if (have_normals) out.normals.emplace_back(values[inx], values[iny], values[inz]);
      }
      if (face_list >= 0) out.face_offsets.push_back(out.face_indices.size());
    }
  }
  return out;
}

void write_ply(std::ostream& out, const std::vector<Eigen::Vector3d>& vertices,
               const std::vector<Eigen::Vector3d>& normals, const std::vector<Eigen::Vector3i>& triangles,
               const std::vector<std::string>& comments, bool binary) {
  const bool with_normals = !normals.empty();
  std::string header = "ply\n";
  header += binary ? "format binary_little_endian 1.0\n" : "format ascii 1.0\n";
  for (const std::string& c : comments) header += "comment " + c + "\n";
  header += "element vertex " + std::to_string(vertices.size()) + "\n";
  header += "property double x\nproperty double y\nproperty double z\n";
  if (with_normals) header += "property double nx\nproperty double ny\nproperty double nz\n";
  if (!triangles.empty()) {
    header += "element face " + std::to_string(triangles.size()) + "\n";
    header += "property list uchar int vertex_indices\n";
  }
  header += "end_header\n";
  out << header;
  std::string body;
  if (binary) {
    const bool swap = !host_is_little_endian();
    body.reserve(vertices.size() * (with_normals ? 48 : 24) + triangles.size() * 13);
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      for (int k = 0; k < 3; ++k) put<double>(body, vertices[i][k], swap);
      if (with_normals)
        for (int k = 0; k < 3; ++k) put<double>(body, normals[i][k], swap);
    }
    for (const Eigen::Vector3i& t : triangles) {
      put<std::uint8_t>(body, 3, false);
      for (int k = 0; k < 3; ++k) put<std::int32_t>(body, t[k], swap);
    }
  } else {
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      body += format_double(vertices[i].x()) + ' ' + format_double(vertices[i].y()) + ' ' + format_double(vertices[i].z());
      if (with_normals)
        body += ' ' + format_double(normals[i].x()) + ' ' + format_double(normals[i].y()) + ' ' +
                format_double(normals[i].z());
      body += '\n';
    }
    for (const Eigen::Vector3i& t : triangles)
      body += "3 " + std::to_string(t[0]) + ' ' + std::to_string(t[1]) + ' ' + std::to_string(t[2]) + '\n';
  }
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
}

}  // namespace basin::cloud::detail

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

/// The header's lines one at a time, with the current line's number for error messages.
class HeaderLines {
 public:
  explicit HeaderLines(const std::string& content) : content_(content) {}

  bool next(std::string_view& line) {
    if (pos_ >= content_.size()) return false;
    std::size_t end = content_.find('\n', pos_);
    if (end == std::string::npos) end = content_.size();
    line = std::string_view(content_).substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = std::min(end + 1, content_.size());
    ++line_number_;
    return true;
  }

  std::string at(const std::string& what) const { return "line " + std::to_string(line_number_) + ": " + what; }

  /// Where the next line starts (after end_header: the data section).
  std::size_t pos() const { return pos_; }

 private:
  const std::string& content_;
  std::size_t pos_ = 0;
  std::size_t line_number_ = 0;
};

/// What the header declares: the data's format and its elements in file order.
struct PlyHeader {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  std::size_t data_start = 0;
};

Format parse_format(const std::string& path, const HeaderLines& lines, const std::vector<std::string_view>& tokens) {
  if (tokens.size() < 2) throw FileError(path, lines.at("format line without a format"));
  if (tokens[1] == "ascii") return Format::kAscii;
  if (tokens[1] == "binary_little_endian") return Format::kLittle;
  if (tokens[1] == "binary_big_endian") return Format::kBig;
  throw FileError(path, lines.at("unknown PLY format '" + std::string(tokens[1]) + "'"));
}

/// The text after "comment", leading blanks removed.
void add_comment(std::string_view line, std::vector<std::string>& comments) {
  std::string_view text = line.substr(line.find("comment") + 7);
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  comments.emplace_back(text);
}

Element parse_element(const std::string& path, const HeaderLines& lines,
                      const std::vector<std::string_view>& tokens) {
  if (tokens.size() != 3) throw FileError(path, lines.at("an element line needs a name and a count"));
  Element element;
  element.name = std::string(tokens[1]);
  const auto result = std::from_chars(tokens[2].data(), tokens[2].data() + tokens[2].size(), element.count);
  if (result.ec != std::errc() || result.ptr != tokens[2].data() + tokens[2].size())
    throw FileError(path, lines.at("bad element count '" + std::string(tokens[2]) + "'"));
  return element;
}

/// "property TYPE NAME" or "property list COUNT_TYPE TYPE NAME".
Property parse_property(const std::string& path, const HeaderLines& lines,
                        const std::vector<std::string_view>& tokens) {
  Property property;
  if (tokens.size() >= 2 && tokens[1] == "list") {
    if (tokens.size() != 5) throw FileError(path, lines.at("a list property needs a count type, a value type and a name"));
    property.is_list = true;
    if (!parse_type(tokens[2], property.count_type) || !is_integer_type(property.count_type))
      throw FileError(path, lines.at("bad list count type '" + std::string(tokens[2]) + "'"));
    if (!parse_type(tokens[3], property.type))
      throw FileError(path, lines.at("unknown type '" + std::string(tokens[3]) + "'"));
    property.name = std::string(tokens[4]);
  } else {
    if (tokens.size() != 3) throw FileError(path, lines.at("a property needs a type and a name"));
    if (!parse_type(tokens[1], property.type))
      throw FileError(path, lines.at("unknown type '" + std::string(tokens[1]) + "'"));
    property.name = std::string(tokens[2]);
  }
  return property;
}

/// The header up to end_header; its comments go to `comments`.
PlyHeader read_header(const std::string& path, const std::string& content, std::vector<std::string>& comments) {
  HeaderLines lines(content);
  std::string_view line;
  if (!lines.next(line) || line != "ply") throw FileError(path, "not a PLY file (it does not start with 'ply')");
  PlyHeader header;
  bool have_format = false, have_end = false;
  while (lines.next(line)) {
    const std::vector<std::string_view> tokens = split_blanks(line);
    if (tokens.empty()) continue;
    const std::string_view key = tokens[0];
    if (key == "format") {
      header.format = parse_format(path, lines, tokens);
      have_format = true;
    } else if (key == "comment" || key == "obj_info") {
      if (key == "comment") add_comment(line, comments);
    } else if (key == "element") {
      header.elements.push_back(parse_element(path, lines, tokens));
    } else if (key == "property") {
      if (header.elements.empty()) throw FileError(path, lines.at("a property before any element"));
      header.elements.back().properties.push_back(parse_property(path, lines, tokens));
    } else if (key == "end_header") {
      have_end = true;
      break;
    } else {
      throw FileError(path, lines.at("unknown header keyword '" + std::string(key.substr(0, 40)) + "'"));
    }
  }
  if (!have_end) throw FileError(path, "truncated PLY header (no 'end_header')");
  if (!have_format) throw FileError(path, "PLY header has no 'format' line");
  header.data_start = lines.pos();
  return header;
}

/// Where x, y, z (and nx, ny, nz, when all three exist) are among the vertex's properties.
struct VertexColumns {
  int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1;
  bool normals() const { return nx >= 0 && ny >= 0 && nz >= 0; }
};

VertexColumns vertex_columns(const std::string& path, const Element& vertex) {
  VertexColumns c;
  for (std::size_t k = 0; k < vertex.properties.size(); ++k) {
    const Property& p = vertex.properties[k];
    if (p.is_list) continue;
    const int index = static_cast<int>(k);
    if (p.name == "x") c.x = index;
    if (p.name == "y") c.y = index;
    if (p.name == "z") c.z = index;
    if (p.name == "nx") c.nx = index;
    if (p.name == "ny") c.ny = index;
    if (p.name == "nz") c.nz = index;
  }
  if (c.x < 0 || c.y < 0 || c.z < 0) throw FileError(path, "the 'vertex' element lacks one of the properties x, y, z");
  return c;
}

/// The face element's vertex-index list (its last one), -1 for any other element or when
/// faces are not wanted.
int face_list_of(const std::string& path, const Element& element, bool want_faces) {
  int face_list = -1;
  if (element.name == "face" && want_faces) {
    for (std::size_t k = 0; k < element.properties.size(); ++k)
      if (element.properties[k].is_list &&
          (element.properties[k].name == "vertex_indices" || element.properties[k].name == "vertex_index"))
        face_list = static_cast<int>(k);
    if (face_list < 0 && element.count > 0)
      throw FileError(path, "the 'face' element has no list property 'vertex_indices'");
  }
  return face_list;
}

/// One list property's values: kept as vertex indices when it is the face list, else skipped.
void read_list(DataReader& reader, const Property& p, bool is_face_list, PlyContent& out) {
  const double count_value = reader.read(p.count_type);
  if (!(count_value >= 0) || count_value > static_cast<double>(std::numeric_limits<std::uint32_t>::max()))
    reader.fail("bad list length " + format_double(count_value));
  const std::uint64_t count = static_cast<std::uint64_t>(count_value);
  if (!reader.can_hold(count, p.type))
    reader.fail("truncated data (a list of " + std::to_string(count) + " values runs past the end of the file)");
  for (std::uint64_t c = 0; c < count; ++c) {
    const double v = reader.read(p.type);
    if (is_face_list) {
      if (!std::isfinite(v) || std::abs(v) > 9.0e15) reader.fail("bad vertex index " + format_double(v));
      out.face_indices.push_back(static_cast<std::int64_t>(v));
    }
  }
}

/// One vertex from its scalar property values: finite coordinates, and its normal if any.
void add_vertex(const DataReader& reader, const std::vector<double>& values, const VertexColumns& c,
                PlyContent& out) {
  const Eigen::Vector3d v(values[c.x], values[c.y], values[c.z]);
  if (!v.allFinite())
    reader.fail("vertex coordinate (" + format_double(v.x()) + ", " + format_double(v.y()) + ", " +
                format_double(v.z()) + ") is not finite");
  out.vertices.push_back(v);
  if (c.normals()) out.normals.emplace_back(values[c.nx], values[c.ny], values[c.nz]);
}

/// Every item of one element: the vertex element's become vertices (and normals), the face
/// list's become faces, the rest is read past.
void read_element(DataReader& reader, const Element& element, const VertexColumns* vertex, int face_list,
                  std::size_t cap, std::vector<double>& values, PlyContent& out) {
  if (vertex) {
    out.vertices.reserve(std::min<std::uint64_t>(element.count, cap));
    if (vertex->normals()) out.normals.reserve(std::min<std::uint64_t>(element.count, cap));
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
      read_list(reader, p, static_cast<int>(k) == face_list, out);
    }
    if (vertex) add_vertex(reader, values, *vertex, out);
    if (face_list >= 0) out.face_offsets.push_back(out.face_indices.size());
  }
}

}  // namespace

PlyContent read_ply(const std::string& path, const std::string& content, bool want_faces) {
  PlyContent out;
  const PlyHeader header = read_header(path, content, out.comments);
  const auto vertex_element = std::find_if(header.elements.begin(), header.elements.end(),
                                           [](const Element& e) { return e.name == "vertex"; });
  if (vertex_element == header.elements.end()) throw FileError(path, "no 'vertex' element");
  const VertexColumns columns = vertex_columns(path, *vertex_element);

  // The data, element by element in header order.
  DataReader reader(path, content, header.data_start, header.format);
  std::vector<double> values;
  for (const Element& element : header.elements) {
    const bool is_vertex = &element == &*vertex_element;
    const int face_list = face_list_of(path, element, want_faces);
    const std::size_t cap = content.size() / 2 + 1;  // never reserve more than the file could hold
    read_element(reader, element, is_vertex ? &columns : nullptr, face_list, cap, values, out);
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

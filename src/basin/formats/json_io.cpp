// The JSON helpers of basin's file formats. See json_io.h.
#include "basin/formats/json_io.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include "basin/core/error.hpp"

namespace basin::formats {

using nlohmann::json;

namespace {

/// A value as it reads in a one-line message: its JSON text, cut short if long.
std::string shown(const json& value) {
  const std::string text = value.dump();
  return text.size() <= 40 ? text : text.substr(0, 37) + "...";
}

}  // namespace

std::string field_path(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}

json JsonReader::parse(const std::string& text) const {
  if (text.empty()) throw FileError(file_, "empty file");
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw FileError(file_, std::string("not valid JSON: ") + e.what());
  }
}

void JsonReader::check_format_version(const json& root, int supported, const std::string& what) const {
  if (!root.is_object()) fail("", "a " + what + " must be a JSON object");
  const json& version = at(root, "format_version", "");
  if (!version.is_number_integer()) fail("format_version", "expected an integer, got " + shown(version));
  if (version.get<std::int64_t>() != supported)
    throw FileError(file_, what + " format_version " + version.dump() + " is not supported (this basin reads " +
                               std::to_string(supported) + ")");
}

void JsonReader::fail(const std::string& where, const std::string& what) const {
  throw FileError(file_, where.empty() ? what : where + ": " + what);
}

const json& JsonReader::at(const json& object, const char* key, const std::string& where) const {
  if (!object.is_object()) fail(where, "expected an object, got " + shown(object));
  const auto it = object.find(key);
  if (it == object.end()) fail(where, std::string("missing field '") + key + "'");
  return *it;
}

double JsonReader::number(const json& value, const std::string& where) const {
  if (!value.is_number()) fail(where, "expected a number, got " + shown(value));
  const double v = value.get<double>();
  if (!std::isfinite(v)) fail(where, "not finite");
  return v;
}

double JsonReader::number(const json& object, const char* key, const std::string& where) const {
  return number(at(object, key, where), field_path(where, key));
}

bool JsonReader::boolean(const json& object, const char* key, const std::string& where) const {
  const json& v = at(object, key, where);
  if (!v.is_boolean()) fail(field_path(where, key), "expected true or false, got " + shown(v));
  return v.get<bool>();
}

std::int64_t JsonReader::integer(const json& object, const char* key, const std::string& where, std::int64_t lo,
                                std::int64_t hi) const {
  const json& v = at(object, key, where);
  // an unsigned value past hi is compared as unsigned (it may not fit std::int64_t)
  const bool in_range = v.is_number_integer() &&
                        (v.is_number_unsigned() ? hi >= 0 && v.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi)
                                                : v.get<std::int64_t>() <= hi) &&
                        v.get<std::int64_t>() >= lo;
  if (!in_range)
    fail(field_path(where, key),
         "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + shown(v));
  return v.get<std::int64_t>();
}

std::uint64_t JsonReader::unsigned_integer(const json& object, const char* key, const std::string& where) const {
  const json& v = at(object, key, where);
  if (!v.is_number_unsigned()) fail(field_path(where, key), "expected an integer >= 0, got " + shown(v));
  return v.get<std::uint64_t>();
}

std::string JsonReader::text(const json& value, const std::string& where) const {
  if (!value.is_string()) fail(where, "expected a string, got " + shown(value));
  return value.get<std::string>();
}

std::string JsonReader::text(const json& object, const char* key, const std::string& where) const {
  return text(at(object, key, where), field_path(where, key));
}

const json& JsonReader::array(const json& object, const char* key, const std::string& where, std::size_t size) const {
  const json& v = at(object, key, where);
  const std::string path = field_path(where, key);
  if (!v.is_array()) fail(path, "expected an array, got " + shown(v));
  if (size && v.size() != size)
    fail(path, "expected " + std::to_string(size) + " values, got " + std::to_string(v.size()));
  return v;
}

Eigen::VectorXd JsonReader::numbers(const json& value, const std::string& where) const {
  if (!value.is_array()) fail(where, "expected an array of numbers, got " + shown(value));
  Eigen::VectorXd v(static_cast<Eigen::Index>(value.size()));
  for (std::size_t i = 0; i < value.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = number(value[i], where + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::VectorXd JsonReader::vector(const json& value, const std::string& where, std::size_t size) const {
  if (!value.is_array() || value.size() != size)
    fail(where, "expected " + std::to_string(size) + " numbers, got " +
                    (value.is_array() ? std::to_string(value.size()) : shown(value)));
  return numbers(value, where);
}

namespace {

Eigen::Quaterniond unit(const JsonReader& r, double w, double x, double y, double z, const std::string& where,
                        double tolerance) {
  const Eigen::Quaterniond q(w, x, y, z);
  if (!(std::abs(q.norm() - 1.0) <= tolerance)) r.fail(where, "quaternion of norm " + std::to_string(q.norm()) + ", not 1");
  return q;
}

}  // namespace

Eigen::Quaterniond JsonReader::quaternion(const json& value, const std::string& where, double tolerance) const {
  const Eigen::VectorXd v = vector(value, where, 4);
  return unit(*this, v[0], v[1], v[2], v[3], where, tolerance);
}

Pose JsonReader::pose(const json& value, const std::string& where, double tolerance) const {
  const Eigen::VectorXd v = vector(value, where, 7);
  return Pose(v.head<3>(), unit(*this, v[3], v[4], v[5], v[6], where, tolerance));
}

json number_or_null(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json pose_json(const Pose& p) {
  return json::array({p.position.x(), p.position.y(), p.position.z(), p.rotation.w(), p.rotation.x(), p.rotation.y(),
                      p.rotation.z()});
}

json position_quaternion_json(const Pose& p) {
  return json{{"position", {p.position.x(), p.position.y(), p.position.z()}},
              {"quaternion", {p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()}}};
}

json vector_json(const Eigen::VectorXd& values) {
  return json(std::vector<double>(values.data(), values.data() + values.size()));
}

}  // namespace basin::formats

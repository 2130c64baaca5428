// basin/formats/json_io.h — internal (a .h, so not installed): the JSON helpers of the
// modules that own a JSON file format (the demonstration set and the grasp plan here, the
// model file in learn, the trial verdict in sim). JSON in basin is read and written with
// nlohmann::json; these are the pieces that recur.
//
// Reading: JsonReader's every failure is a basin::FileError "<file>: <field>: <what is
// wrong>", one line. `where` is the field's path in the document ("examples[3].motor", ""
// for the top level) and `key` a member of the object at `where`. Numbers must be finite:
// JSON text holds no NaN and the parser refuses an overflow such as 1e999, but a document
// built in memory may hold either.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "basin/core/pose.hpp"

namespace basin::formats {

class JsonReader {
 public:
  /// `file` names the document in every message (a path, or e.g. "<grasp plan>").
  explicit JsonReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  /// `text` parsed: "empty file" for no text, "not valid JSON: ..." for bad text.
  nlohmann::json parse(const std::string& text) const;
  /// Requires `root` to be an object whose "format_version" is the integer `supported`;
  /// another version fails with "<what> format_version N is not supported (this basin
  /// reads M)".
  void check_format_version(const nlohmann::json& root, int supported, const std::string& what) const;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const;

  /// The member `key` of `object` (which lies at `where`).
  const nlohmann::json& at(const nlohmann::json& object, const char* key, const std::string& where) const;
  /// A finite number.
  double number(const nlohmann::json& value, const std::string& where) const;
  double number(const nlohmann::json& object, const char* key, const std::string& where) const;
  bool boolean(const nlohmann::json& object, const char* key, const std::string& where) const;
  /// An integer (a JSON number without fraction or exponent) in [lo, hi].
  std::int64_t integer(const nlohmann::json& object, const char* key, const std::string& where, std::int64_t lo,
                       std::int64_t hi) const;
  /// A non-negative integer of up to 64 bits (a seed, a count).
  std::uint64_t unsigned_integer(const nlohmann::json& object, const char* key, const std::string& where) const;
  std::string text(const nlohmann::json& value, const std::string& where) const;
  std::string text(const nlohmann::json& object, const char* key, const std::string& where) const;
  /// An array; of exactly `size` elements unless `size` is 0.
  const nlohmann::json& array(const nlohmann::json& object, const char* key, const std::string& where,
                              std::size_t size = 0) const;
  /// An array of exactly `size` finite numbers.
  Eigen::VectorXd vector(const nlohmann::json& value, const std::string& where, std::size_t size) const;
  /// An array of finite numbers, of any length.
  Eigen::VectorXd numbers(const nlohmann::json& value, const std::string& where) const;
  /// Four numbers [w, x, y, z] of norm within `tolerance` of 1, as stored (not normalised).
  Eigen::Quaterniond quaternion(const nlohmann::json& value, const std::string& where, double tolerance) const;
  /// Seven numbers [x, y, z, qw, qx, qy, qz] whose quaternion's norm is within `tolerance`
  /// of 1, as stored (not normalised).
  Pose pose(const nlohmann::json& value, const std::string& where, double tolerance) const;

 private:
  std::string file_;
};

/// `where` + "." + `key` ("key" at the top level, where = "").
std::string field_path(const std::string& where, const std::string& key);

/// Writing, at full precision (nlohmann prints the shortest text that reads back exactly).
/// A number, or null if it is not finite (JSON has no NaN or infinity).
nlohmann::json number_or_null(double value);
/// Seven numbers [x, y, z, qw, qx, qy, qz].
nlohmann::json pose_json(const Pose& pose);
/// {"position": [x, y, z], "quaternion": [w, x, y, z]}.
nlohmann::json position_quaternion_json(const Pose& pose);
/// The values as an array.
nlohmann::json vector_json(const Eigen::VectorXd& values);

}  // namespace basin::formats

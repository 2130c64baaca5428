// The JSON helpers every file format shares (formats/json_io.h): what JSON text cannot
// hold but a document built in memory can (NaN, infinity), the fields' paths in messages,
// long values cut short, and the writers' shapes.
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "basin/core/error.hpp"
#include "basin/formats/json_io.h"

namespace basin::formats {
namespace {

using nlohmann::json;

std::string error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonReader, NumbersMustBeFinite) {
  const JsonReader r("doc.json");
  const json j = {{"x", std::numeric_limits<double>::quiet_NaN()},
                  {"y", std::numeric_limits<double>::infinity()},
                  {"z", 0.25},
                  {"v", {1.0, std::nan("")}}};
  EXPECT_EQ(r.number(j, "z", "a"), 0.25);
  EXPECT_EQ(error_of([&] { r.number(j, "x", "a"); }), "doc.json: a.x: not finite");
  EXPECT_EQ(error_of([&] { r.number(j, "y", ""); }), "doc.json: y: not finite");
  EXPECT_EQ(error_of([&] { r.vector(j.at("v"), "a.v", 2); }), "doc.json: a.v[1]: not finite");
  EXPECT_EQ(error_of([&] { r.numbers(j.at("v"), "a.v"); }), "doc.json: a.v[1]: not finite");
}

// Integers in a range, and unsigned ones of 64 bits: the bounds themselves pass, one past each
// bound, a fraction, text and an unsigned value past INT64_MAX fail naming the field.
TEST(JsonReader, IntegersInTheirRange) {
  const JsonReader r("doc.json");
  const nlohmann::json j = r.parse(R"({"lo": -1, "hi": 7, "below": -2, "above": 8, "half": 1.5, "s": "3",
                                       "big": 18446744073709551615, "neg": -1})");
  EXPECT_EQ(r.integer(j, "lo", "", -1, 7), -1);
  EXPECT_EQ(r.integer(j, "hi", "", -1, 7), 7);
  EXPECT_EQ(error_of([&] { r.integer(j, "below", "a", -1, 7); }), "doc.json: a.below: expected an integer in [-1, 7], got -2");
  EXPECT_EQ(error_of([&] { r.integer(j, "above", "", -1, 7); }), "doc.json: above: expected an integer in [-1, 7], got 8");
  EXPECT_EQ(error_of([&] { r.integer(j, "half", "", -1, 7); }), "doc.json: half: expected an integer in [-1, 7], got 1.5");
  EXPECT_EQ(error_of([&] { r.integer(j, "s", "", -1, 7); }), "doc.json: s: expected an integer in [-1, 7], got \"3\"");
  EXPECT_NE(error_of([&] { r.integer(j, "big", "", 0, std::numeric_limits<std::int64_t>::max()); }), "");
  EXPECT_EQ(error_of([&] { r.integer(j, "big", "", -5, -1); }).find("doc.json: big: expected an integer in [-5, -1]"), 0u);
  EXPECT_EQ(r.unsigned_integer(j, "big", ""), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(error_of([&] { r.unsigned_integer(j, "neg", ""); }), "doc.json: neg: expected an integer >= 0, got -1");
}

TEST(JsonReader, MessagesNameTheField) {
  const JsonReader r("doc.json");
  const json j = {{"s", "text"}, {"b", 1}, {"a", {1, 2, 3}}, {"long", std::string(100, 'x')}};
  EXPECT_EQ(error_of([&] { r.at(j, "missing", "top"); }), "doc.json: top: missing field 'missing'");
  EXPECT_EQ(error_of([&] { r.number(j, "s", "top"); }), "doc.json: top.s: expected a number, got \"text\"");
  EXPECT_EQ(error_of([&] { r.boolean(j, "b", ""); }), "doc.json: b: expected true or false, got 1");
  EXPECT_EQ(error_of([&] { r.text(j, "a", ""); }), "doc.json: a: expected a string, got [1,2,3]");
  EXPECT_EQ(error_of([&] { r.array(j, "a", "", 2); }), "doc.json: a: expected 2 values, got 3");
  EXPECT_EQ(error_of([&] { r.vector(j.at("a"), "a", 4); }), "doc.json: a: expected 4 numbers, got 3");
  EXPECT_EQ(error_of([&] { r.at(j.at("s"), "k", "s"); }), "doc.json: s: expected an object, got \"text\"");
  // A long value is cut short: the message stays one short line.
  const std::string e = error_of([&] { r.number(j, "long", ""); });
  EXPECT_LT(e.size(), 100u) << e;
  EXPECT_NE(e.find("..."), std::string::npos) << e;
  EXPECT_EQ(error_of([&] { r.parse(""); }), "doc.json: empty file");
  EXPECT_EQ(error_of([&] { r.parse("{\"a\": 1"); }).rfind("doc.json: not valid JSON: ", 0), 0u);
}

TEST(JsonReader, FormatVersion) {
  const JsonReader r("doc.json");
  EXPECT_EQ(error_of([&] { r.check_format_version(json{{"format_version", 1}}, 1, "thing"); }), "");
  EXPECT_EQ(error_of([&] { r.check_format_version(json{{"format_version", 3}}, 1, "thing"); }),
            "doc.json: thing format_version 3 is not supported (this basin reads 1)");
  EXPECT_EQ(error_of([&] { r.check_format_version(json{{"format_version", 1.0}}, 1, "thing"); }),
            "doc.json: format_version: expected an integer, got 1.0");
  EXPECT_EQ(error_of([&] { r.check_format_version(json{{"format_version", 4294967297}}, 1, "thing"); }),
            "doc.json: thing format_version 4294967297 is not supported (this basin reads 1)");
  EXPECT_EQ(error_of([&] { r.check_format_version(json::array(), 1, "thing"); }),
            "doc.json: a thing must be a JSON object");
  EXPECT_EQ(error_of([&] { r.check_format_version(json::object(), 1, "thing"); }),
            "doc.json: missing field 'format_version'");
}

// Poses and quaternions as stored (the caller decides whether to renormalise), within the
// caller's tolerance of unit norm.
TEST(JsonReader, PosesAndQuaternions) {
  const JsonReader r("doc.json");
  const json p = {0.1, 0.2, 0.3, 1.0005, 0.0, 0.0, 0.0};
  const Pose pose = r.pose(p, "p", 1e-3);
  EXPECT_EQ(pose.position, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(pose.rotation.w(), 1.0005);
  EXPECT_EQ(error_of([&] { r.pose(p, "p", 1e-6); }).rfind("doc.json: p: quaternion of norm 1.0005", 0), 0u);
  EXPECT_EQ(r.quaternion(json{0.0, 1.0, 0.0, 0.0}, "q", 1e-6).x(), 1.0);
  EXPECT_EQ(error_of([&] { r.quaternion(json{0.0, 0.0, 0.0, 0.0}, "q", 1e-3); }),
            "doc.json: q: quaternion of norm 0.000000, not 1");
}

TEST(JsonWriters, Shapes) {
  const Pose p(Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5));
  EXPECT_EQ(pose_json(p).dump(), "[1.0,2.0,3.0,0.5,0.5,-0.5,0.5]");
  EXPECT_EQ(position_quaternion_json(p).dump(), "{\"position\":[1.0,2.0,3.0],\"quaternion\":[0.5,0.5,-0.5,0.5]}");
  EXPECT_EQ(vector_json(Eigen::Vector2d(0.1, -2)).dump(), "[0.1,-2.0]");
  EXPECT_EQ(vector_json(Eigen::VectorXd()).dump(), "[]");
  EXPECT_EQ(number_or_null(std::nan("")).dump(), "null");
  EXPECT_EQ(number_or_null(-std::numeric_limits<double>::infinity()).dump(), "null");
  EXPECT_EQ(number_or_null(0.1).dump(), "0.1");
  // Full precision: the text reads back to the same double.
  const double third = 1.0 / 3.0;
  EXPECT_EQ(json::parse(number_or_null(third).dump()).get<double>(), third);
}

}  // namespace
}  // namespace basin::formats

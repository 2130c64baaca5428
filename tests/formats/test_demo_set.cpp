// The demonstration set's file: round trips, and hostile files refused with one line naming
// the file and the field.
#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/formats/demo_set.hpp"
#include "hostile.hpp"

namespace basin::formats {
namespace {

using formats::test::expect_refused;
using formats::test::expect_text_refused;
using nlohmann::json;

const std::string kDemoDir = std::string(BASIN_DATA_DIR) + "/demos";

const DemoSet& shipped() {
  static const DemoSet set = load_demo_set(kDemoDir + "/demos.json");
  return set;
}

TEST(DemoSet, RefusesAnotherVersion) {
  const std::string path = formats::test::scratch("demo_v2") + "/demos.json";
  write_file_atomic(path, R"({"format_version": 2, "hand": "x", "joint_names": ["a"], "examples": []})");
  try {
    load_demo_set(path);
    FAIL() << "version 2 was accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("format_version 2"), std::string::npos) << e.what();
  }
}

TEST(DemoSet, RoundTrip) {
  const DemoSet& set = shipped();
  const DemoSet back = load_demo_set(kDemoDir + "/demos.json");
  EXPECT_EQ(demo_set_to_json(back), demo_set_to_json(set));
}

// A set of one example with one two-sample trajectory, for two joints.
DemoSet tiny_set() {
  DemoSet set;
  set.generator = "test";
  set.hand = "toy";
  set.joint_names = {"a", "b"};
  set.link_names = {"palm", "tip"};
  set.clouds.push_back(DemoCloud{"mug", {"mug_view0.pcd"}, 0.004});
  DemoExample e;
  e.type = "rim";
  e.object = "mug";
  e.world_T_wrist.position = Eigen::Vector3d(0.1, 0.0, 0.2);
  e.configuration = Eigen::Vector2d(0.5, 0.25);
  e.contacts = {{"tip", 2}};
  e.tried = 3;
  DemoTrajectory t;
  t.t = {0.0, 0.5};
  t.world_T_wrist = {Pose(), e.world_T_wrist};
  t.final_T_wrist = {Pose(), Pose()};
  t.configuration = {Eigen::Vector2d(0.0, 0.0), e.configuration};
  t.motor = {0.0, 1.0};
  e.bundle.push_back(t);
  set.examples.push_back(e);
  return set;
}

TEST(DemoSet, TinySetRoundTrips) {
  const std::string path = formats::test::scratch("demo_tiny") + "/demos.json";
  save_demo_set(path, tiny_set());
  const DemoSet back = load_demo_set(path);
  ASSERT_EQ(back.examples.size(), 1u);
  EXPECT_EQ(back.examples[0].configuration, tiny_set().examples[0].configuration);
  EXPECT_EQ(back.examples[0].bundle[0].t, tiny_set().examples[0].bundle[0].t);
  EXPECT_EQ(back.cloud_of("mug")->files, tiny_set().clouds[0].files);
  EXPECT_EQ(demo_set_to_json(back), demo_set_to_json(tiny_set()));
}

TEST(DemoSet, RefusesHostileFiles) {
  const std::string dir = formats::test::scratch("demo_hostile");
  const std::string path = dir + "/demos.json";
  const auto load = [](const std::string& p) { load_demo_set(p); };
  const json good = json::parse(demo_set_to_json(tiny_set()));
  auto with = [&](const std::function<void(json&)>& change) {
    json j = good;
    change(j);
    return j.dump();
  };
  expect_refused(load, dir + "/missing.json", "no such file");
  expect_refused(load, dir, "directory");
  expect_text_refused(load, path, "", "empty file");
  const std::string text = good.dump();
  expect_text_refused(load, path, text.substr(0, text.size() / 2), "not valid JSON");
  expect_text_refused(load, path, "[1, 2]", "must be a JSON object");
  expect_text_refused(load, path, with([](json& j) { j.erase("format_version"); }), "format_version");
  expect_text_refused(load, path, with([](json& j) { j["format_version"] = "1"; }), "format_version");
  expect_text_refused(load, path, with([](json& j) { j["format_version"] = 1.5; }), "format_version");
  expect_text_refused(load, path, with([](json& j) { j["format_version"] = 7; }), "format_version 7 is not supported");
  expect_text_refused(load, path, with([](json& j) { j.erase("hand"); }), "hand");
  expect_text_refused(load, path, with([](json& j) { j["joint_names"] = json::array(); }), "joint_names");
  expect_text_refused(load, path, with([](json& j) { j["joint_names"][1] = 4; }), "joint_names");
  expect_text_refused(load, path, with([](json& j) { j["clouds"]["mug"]["files"] = json::array(); }), "clouds.mug.files");
  // NaN is not JSON, and an overflow is refused by the parser.
  std::string nan = text;
  nan.replace(nan.find("\"motor\":1.0"), 11, "\"motor\":NaN");
  expect_text_refused(load, path, nan, "not valid JSON");
  std::string overflow = text;
  overflow.replace(overflow.find("\"motor\":1.0"), 11, "\"motor\":1e999");
  expect_text_refused(load, path, overflow, "not valid JSON");
  // Wrong types and sizes name the field.
  expect_text_refused(load, path, with([](json& j) { j["examples"][0]["motor"] = "full"; }), "examples[0].motor");
  expect_text_refused(load, path, with([](json& j) { j["examples"][0]["configuration"] = json::array({0.1}); }),
                      "examples[0].configuration");
  expect_text_refused(load, path, with([](json& j) { j["examples"][0]["wrist_pose"] = json::array({0, 0, 0, 1, 0, 0}); }),
                      "examples[0].wrist_pose");
  expect_text_refused(load, path, with([](json& j) { j["examples"][0]["object_pose"] = json::array({0, 0, 0, 2, 0, 0, 0}); }),
                      "examples[0].object_pose: quaternion of norm 2");
  expect_text_refused(load, path, with([](json& j) { j["examples"][0]["contacts"] = json::array({1, 2}); }), "examples[0].contacts");
  expect_text_refused(load, path, with([](json& j) { j["examples"][0]["bundle"][0]["motor"] = json::array({0.0}); }),
                      "examples[0].bundle[0].motor");
  expect_text_refused(load, path, with([](json& j) { j["examples"][0]["bundle"][0]["t"] = json::array({0.5, 0.5}); }),
                      "examples[0].bundle[0].t: times must increase strictly");
  expect_text_refused(load, path, with([](json& j) { j["examples"][0]["bundle"][0]["t"] = json::array(); }),
                      "examples[0].bundle[0].t");
  expect_text_refused(load, path, with([](json& j) { j["examples"][0]["bundle"][0]["configuration"][1] = json::array({0.1, 0.2, 0.3}); }),
                      "examples[0].bundle[0].configuration[1]");
  expect_text_refused(load, path, with([](json& j) { j["examples"][0].erase("bundle"); }), "missing field 'bundle'");
  expect_text_refused(load, path, with([](json& j) { j["examples"] = json::array({json{{"type", "rim"}}}); }), "examples[0]");
}

}  // namespace
}  // namespace basin::formats

// Bad input files: each gives a basin::FileError naming the file and the offending thing.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/hand/hand_model.hpp"

namespace basin::hand {
namespace {

namespace fs = std::filesystem;

const std::string kLinks =
    R"(<link name="base"><collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision></link>
  <link name="finger"><collision><origin xyz="0.02 0 0"/><geometry><box size="0.04 0.01 0.01"/></geometry></collision></link>
  <link name="tip"><collision><origin xyz="0.01 0 0"/><geometry><cylinder radius="0.005" length="0.02"/></geometry></collision></link>)";
const std::string kJoints =
    R"(<joint name="j1" type="revolute"><parent link="base"/><child link="finger"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="finger"/><child link="tip"/>
    <origin xyz="0.04 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="1.5" effort="1" velocity="1"/></joint>)";
const std::string kSynergy =
    R"({"format_version": 1, "wrist_link": "base", "actuator_reduction": 2.0,
  "joints": [{"name": "j1", "transmission": 1.0, "stiffness": 1.0}, {"name": "j2", "transmission": 0.5, "stiffness": 2.0}],
  "contact_links": ["finger", "tip"]})";

std::string robot(const std::string& body) { return "<robot name=\"test\">" + body + "</robot>"; }

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("basin_test_hand_bad_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    write_file_atomic(path, text);
    return path;
  }
  /// Loads and returns the FileError message, or "" if it loaded.
  std::string error(const std::string& urdf, const std::string& synergy,
                    std::string* which = nullptr) {
    const std::string u = write("hand.urdf", urdf), s = write("hand.synergy.json", synergy);
    try {
      HandModel::load(u, s);
    } catch (const FileError& e) {
      if (which) *which = e.path() == u ? "urdf" : e.path() == s ? "synergy" : e.path();
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST_F(BadInput, TheValidBaseLoads) {
  const std::string u = write("hand.urdf", robot(kLinks + kJoints)),
                    s = write("hand.synergy.json", kSynergy);
  const HandModel m = HandModel::load(u, s);
  EXPECT_EQ(m.num_dofs(), 2);
  EXPECT_EQ(m.num_links(), 3);
  EXPECT_NEAR(m.synergy().closing_multiplier, std::max(1.5 * 1.0 / 1.0, 1.5 * 2.0 / 0.5), 1e-12);
}

TEST_F(BadInput, MissingFiles) {
  const std::string s = write("hand.synergy.json", kSynergy);
  try {
    HandModel::load((dir_ / "nope.urdf").string(), s);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_CONTAINS(e.what(), "nope.urdf");
  }
  const std::string u = write("hand.urdf", robot(kLinks + kJoints));
  EXPECT_THROW(HandModel::load(u, (dir_ / "nope.json").string()), FileError);
}

TEST_F(BadInput, MalformedXmlAndJson) {
  std::string which;
  EXPECT_CONTAINS(error("<robot name=\"x\"><link name=", kSynergy, &which), "not a valid URDF");
  EXPECT_EQ(which, "urdf");
  EXPECT_CONTAINS(error(robot(kLinks + kJoints), "{\"format_version\": 1,", &which),
                  "not valid JSON");
  EXPECT_EQ(which, "synergy");
}

TEST_F(BadInput, ALinkWithoutJointMakesTwoRoots) {
  // the joint to "tip" is missing: tip is a second root
  const std::string joints = kJoints.substr(0, kJoints.find("<joint name=\"j2\""));
  EXPECT_CONTAINS(error(robot(kLinks + joints), kSynergy), "root");
}

TEST_F(BadInput, AJointNamingAMissingLink) {
  const std::string joints =
      kJoints +
      R"(<joint name="j3" type="fixed"><parent link="tip"/><child link="ghost"/></joint>)";
  EXPECT_CONTAINS(error(robot(kLinks + joints), kSynergy), "ghost");
}

TEST_F(BadInput, ASynergyJointMissingFromTheUrdf) {
  std::string synergy = kSynergy;
  synergy.replace(synergy.find("\"j2\""), 4, "\"j9\"");
  std::string which;
  const std::string msg = error(robot(kLinks + kJoints), synergy, &which);
  EXPECT_CONTAINS(msg, "unknown joint [j9]");
  EXPECT_EQ(which, "synergy");
}

TEST_F(BadInput, AUrdfJointMissingFromTheSynergy) {
  const std::string synergy =
      R"({"format_version": 1, "wrist_link": "base", "actuator_reduction": 2.0,
    "joints": [{"name": "j1", "transmission": 1.0, "stiffness": 1.0}], "contact_links": []})";
  EXPECT_CONTAINS(error(robot(kLinks + kJoints), synergy), "joint [j2]");
}

TEST_F(BadInput, CyclesAreRefused) {
  // tip -> finger again: finger has two parents (a cycle finger -> tip -> finger)
  const std::string cycle =
      kJoints +
      R"(<joint name="back" type="fixed"><parent link="tip"/><child link="finger"/></joint>)";
  const std::string msg = error(robot(kLinks + cycle), kSynergy);
  EXPECT_CONTAINS(msg, "finger");
  EXPECT_CONTAINS(msg, "cycle");
  // a pure cycle: no root at all
  const std::string ring = R"(<link name="a"/><link name="b"/>
    <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
    <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>)";
  EXPECT_CONTAINS(error(robot(ring), kSynergy), "cycle");
}

TEST_F(BadInput, UnknownLinksInTheSynergyFile) {
  std::string synergy = kSynergy;
  synergy.replace(synergy.find("\"tip\"]"), 5, "\"thumb\"");
  EXPECT_CONTAINS(error(robot(kLinks + kJoints), synergy), "unknown link [thumb]");
  synergy = kSynergy;
  synergy.replace(synergy.find("\"base\""), 6, "\"arm\"");
  const std::string msg = error(robot(kLinks + kJoints), synergy);
  EXPECT_CONTAINS(msg, "wrist_link");
  EXPECT_CONTAINS(msg, "[arm]");
}

TEST_F(BadInput, NonFiniteNumbers) {
  std::string joints = kJoints;
  joints.replace(joints.find("0 0 0.01"), 8, "0 nan 0.01");
  EXPECT_CONTAINS(error(robot(kLinks + joints), kSynergy), "j1");
  std::string links = kLinks;
  links.replace(links.find("0.04 0.01 0.01"), 14, "0.04 inf 0.01");
  EXPECT_CONTAINS(error(robot(links + kJoints), kSynergy), "finger");
  joints = kJoints;
  joints.replace(joints.find("upper=\"1.5\""), 11, "upper=\"1e999\"");
  EXPECT_CONTAINS(error(robot(kLinks + joints), kSynergy), "j1");
  std::string synergy = kSynergy;
  synergy.replace(synergy.find("\"transmission\": 0.5"), 19, "\"transmission\": 1e999");
  const std::string msg = error(robot(kLinks + kJoints), synergy);
  EXPECT_CONTAINS(msg, "transmission");
  EXPECT_CONTAINS(msg, "j2");
}

TEST_F(BadInput, OutOfRangeValues) {
  std::string synergy = kSynergy;
  synergy.replace(synergy.find("\"stiffness\": 2.0"), 16, "\"stiffness\": -2.0");
  EXPECT_CONTAINS(error(robot(kLinks + kJoints), synergy), "stiffness (j2)");
  synergy = kSynergy;
  synergy.replace(synergy.find("2.0,"), 4, "0.0,");
  EXPECT_CONTAINS(error(robot(kLinks + kJoints), synergy), "actuator_reduction");
  std::string links = kLinks;
  links.replace(links.find("radius=\"0.005\""), 14, "radius=\"-0.005\"");
  EXPECT_CONTAINS(error(robot(links + kJoints), kSynergy), "tip");
  std::string joints = kJoints;
  joints.replace(joints.find("lower=\"0\""), 9, "lower=\"2\"");
  EXPECT_CONTAINS(error(robot(kLinks + joints), kSynergy), "j1");
  synergy = kSynergy;
  synergy.replace(synergy.find("\"format_version\": 1"), 19, "\"format_version\": 2");
  EXPECT_CONTAINS(error(robot(kLinks + kJoints), synergy), "format_version");
  synergy = kSynergy;
  synergy.replace(synergy.find("\"contact_links\""), 15, "\"contact_link\"");
  EXPECT_CONTAINS(error(robot(kLinks + kJoints), synergy), "unknown key \"contact_link\"");
}

TEST_F(BadInput, UnsupportedUrdfFeatures) {
  std::string links = kLinks;
  const std::string cylinder = "<cylinder radius=\"0.005\" length=\"0.02\"/>";
  links.replace(links.find(cylinder), cylinder.size(), "<mesh filename=\"tip.stl\"/>");
  EXPECT_CONTAINS(error(robot(links + kJoints), kSynergy), "mesh");
  std::string joints = kJoints;
  joints.replace(joints.find("type=\"revolute\""), 15, "type=\"continuous\"");
  EXPECT_CONTAINS(error(robot(kLinks + joints), kSynergy), "j1");
  joints = kJoints;
  joints.replace(joints.find("</joint>"), 8, "<mimic joint=\"nobody\"/></joint>");
  EXPECT_CONTAINS(error(robot(kLinks + joints), kSynergy), "nobody");
}

TEST_F(BadInput, MimicJointsMustNotBeListedAndMustLeaveARange) {
  // j2 mimics j1 ×2: j1's range shrinks to [0, 0.75] so that j2 stays within [0, 1.5]
  std::string joints = kJoints;
  joints.replace(joints.rfind("</joint>"), 8, "<mimic joint=\"j1\" multiplier=\"2\"/></joint>");
  const std::string one = R"({"format_version": 1, "wrist_link": "base", "actuator_reduction": 2.0,
    "joints": [{"name": "j1", "transmission": 1.0, "stiffness": 1.0}], "contact_links": []})";
  const std::string u = write("m.urdf", robot(kLinks + joints)), s = write("m.json", one);
  const HandModel m = HandModel::load(u, s);
  EXPECT_EQ(m.num_dofs(), 1);
  EXPECT_DOUBLE_EQ(m.upper_limits()[0], 0.75);
  EXPECT_CONTAINS(error(robot(kLinks + joints), kSynergy), "mimic joint");
}

}  // namespace
}  // namespace basin::hand

// `basin hand` end to end: the JSON it writes equals forward kinematics of the library at
// the same motor position; usage errors exit 2, bad files exit 1; --export-mesh writes PLY.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "basin/core/io.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/hand/synergy.hpp"

namespace basin::hand {
namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string command = std::string(BASIN_EXE) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("basin_test_hand_cli_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

const std::string kUrdf = std::string(BASIN_DATA_DIR) + "/hands/softhand.urdf";
const std::string kSynergy = std::string(BASIN_DATA_DIR) + "/hands/softhand.synergy.json";

TEST(HandCli, LinkPosesEqualForwardKinematics) {
  const fs::path dir = scratch("poses");
  const std::string out = (dir / "links.json").string();
  ASSERT_EQ(run("hand --hand " + kUrdf + " --synergy " + kSynergy + " --sigma 0.5 --out " + out),
            0);
  const nlohmann::json doc = nlohmann::json::parse(read_file(out));
  ASSERT_EQ(doc.size(), 1u);  // exactly {"links": [...]}
  const HandModel m = HandModel::load(kUrdf, kSynergy);
  HandData d(m);
  forward_kinematics(m, d, Pose::identity(), free_space_closing(m, 0.5));
  ASSERT_EQ(doc.at("links").size(), static_cast<std::size_t>(m.num_links()));
  for (int l = 0; l < m.num_links(); ++l) {
    const nlohmann::json& link = doc["links"][static_cast<std::size_t>(l)];
    EXPECT_EQ(link.size(), 3u);
    EXPECT_EQ(link.at("name").get<std::string>(), m.link(l).name);
    const auto p = link.at("position").get<std::vector<double>>();
    const auto q = link.at("quaternion").get<std::vector<double>>();  // w, x, y, z
    ASSERT_EQ(p.size(), 3u);
    ASSERT_EQ(q.size(), 4u);
    const Pose& expected = d.world_T_link[static_cast<std::size_t>(l)];
    EXPECT_LT((Eigen::Vector3d(p[0], p[1], p[2]) - expected.position).norm(), 1e-12);
    const Eigen::Quaterniond got(q[0], q[1], q[2], q[3]);
    EXPECT_NEAR(std::abs(got.dot(expected.rotation)), 1.0, 1e-12);
    EXPECT_GE(q[0], 0.0);
  }
}

TEST(HandCli, ExportMeshAndSummary) {
  const fs::path dir = scratch("mesh");
  const std::string ply = (dir / "hand.ply").string();
  ASSERT_EQ(run("hand --sigma 1 --export-mesh " + ply), 0);
  EXPECT_EQ(read_file(ply).rfind("ply\n", 0), 0u);
  EXPECT_EQ(run("hand"), 0);
  EXPECT_EQ(run("hand --help"), 0);
}

TEST(HandCli, ErrorsExitWithTheRightCode) {
  const fs::path dir = scratch("errors");
  EXPECT_EQ(run("hand --sigma 1.5 --out " + (dir / "x.json").string()), 2);
  EXPECT_EQ(run("hand --sigma nope"), 2);
  EXPECT_EQ(run("hand --hand " + kUrdf), 2);  // --synergy missing
  EXPECT_EQ(run("hand --hand " + (dir / "missing.urdf").string() + " --synergy " + kSynergy), 1);
  EXPECT_EQ(run("hand --export-mesh " + (dir / "hand.obj").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "x.json"));
  EXPECT_FALSE(fs::exists(dir / "hand.obj"));
}

}  // namespace
}  // namespace basin::hand

// `basin execute` end to end: a good plan gives trial.json and the CSV (with and without the
// rest rule, --full-phases); bad usage exits 2,
// bad files exit 1, and nothing is left half-written.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "basin/core/io.hpp"
#include "basin/formats/grasp_plan.hpp"
#include "sim_test_util.hpp"

namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd = std::string(BASIN_EXE) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("basin_sim_cli_" + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string operator/(const std::string& f) const { return (path / f).string(); }
};

TEST(ExecuteCli, RunsAPlan) {
  TempDir dir;
  basin::formats::GraspPlan plan;
  plan.grasps.push_back(basin::sim::test::saucepan_handle_grasp());
  basin::formats::save_grasp_plan(dir / "plan.json", plan);
  ASSERT_EQ(run("execute --grasp " + (dir / "plan.json") + " --object saucepan --no-disturbances --record " + (dir / "run.csv") +
                " --out " + (dir / "trial.json")),
            0);
  const nlohmann::json j = nlohmann::json::parse(basin::read_file(dir / "trial.json"));
  EXPECT_TRUE(j.at("success_lift").get<bool>());
  EXPECT_FALSE(j.at("success_strict").get<bool>());  // no disturbance test was run
  EXPECT_LT(j.at("displacement_m").get<double>(), 0.05);
  EXPECT_TRUE(j.contains("rotation_deg"));
  EXPECT_EQ(j.at("reason").get<std::string>(), "no disturbance test");
  EXPECT_EQ(j.at("equilibrium").at("configuration").size(), 19u);
  std::ifstream csv(dir / "run.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("index_inner_joint"), std::string::npos);
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  // The rest rule ended the hold once the pan was still in the hand: fewer than 5 s every
  // 10 ms, and at least the approach, close, settle, lift (3 s) and the rule's 0.2 s window.
  EXPECT_EQ(j.at("ended_at_rest").get<int>(), 1);
  EXPECT_LT(j.at("steps").get<long>(), 5000);
  EXPECT_GE(rows, 320);
  EXPECT_LT(rows, 500);
  // --full-phases: the whole 2 s hold, the same verdict.
  ASSERT_EQ(run("execute --grasp " + (dir / "plan.json") + " --object saucepan --no-disturbances --full-phases --out " +
                (dir / "full.json")),
            0);
  const nlohmann::json f = nlohmann::json::parse(basin::read_file(dir / "full.json"));
  EXPECT_EQ(f.at("ended_at_rest").get<int>(), 0);
  EXPECT_EQ(f.at("steps").get<long>(), 5000);
  EXPECT_EQ(f.at("success_lift").get<bool>(), j.at("success_lift").get<bool>());
}

// --wrist-error: the verdict records the drawn error, of exactly the asked size, and the
// executed wrist's final pose (the kinematic wrist at the equilibrium) is the planned one
// moved by it; without the flags the error is zero and the plan runs as given.
TEST(ExecuteCli, WristErrorMovesTheExecutedWristByExactlyTheDrawnError) {
  TempDir dir;
  basin::formats::GraspPlan plan;
  plan.grasps.push_back(basin::sim::test::saucepan_handle_grasp());
  basin::formats::save_grasp_plan(dir / "plan.json", plan);
  const std::string base = "execute --grasp " + (dir / "plan.json") + " --object saucepan --no-disturbances";
  ASSERT_EQ(run(base + " --out " + (dir / "plain.json")), 0);
  ASSERT_EQ(run(base + " --wrist-error 0.002 --wrist-error-deg 1 --wrist-error-seed 3 --out " + (dir / "moved.json")), 0);
  ASSERT_EQ(run(base + " --wrist-error 0.002 --wrist-error-deg 1 --wrist-error-seed 4 --out " + (dir / "other.json")), 0);
  const nlohmann::json plain = nlohmann::json::parse(basin::read_file(dir / "plain.json"));
  const nlohmann::json moved = nlohmann::json::parse(basin::read_file(dir / "moved.json"));
  const nlohmann::json other = nlohmann::json::parse(basin::read_file(dir / "other.json"));
  auto vec = [](const nlohmann::json& a) { return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>()); };
  EXPECT_EQ(vec(plain.at("wrist_error").at("shift_m")).norm(), 0.0);
  EXPECT_EQ(plain.at("wrist_error").at("m").get<double>(), 0.0);
  const Eigen::Vector3d shift = vec(moved.at("wrist_error").at("shift_m"));
  const Eigen::Vector3d turn = vec(moved.at("wrist_error").at("rotation_rad"));
  EXPECT_NEAR(shift.norm(), 0.002, 1e-12);
  EXPECT_NEAR(turn.norm(), M_PI / 180.0, 1e-12);
  EXPECT_EQ(moved.at("wrist_error").at("seed").get<int>(), 3);
  EXPECT_GT((vec(other.at("wrist_error").at("shift_m")) - shift).norm(), 1e-4);  // another seed, another draw
  // The wrist is driven kinematically, so at the equilibrium it sits where the trajectory ends.
  const Eigen::Vector3d p0 = vec(plain.at("equilibrium").at("wrist").at("position"));
  const Eigen::Vector3d p1 = vec(moved.at("equilibrium").at("wrist").at("position"));
  EXPECT_LT((p1 - p0 - shift).norm(), 1e-5) << (p1 - p0).transpose() << " vs " << shift.transpose();
  auto quat = [](const nlohmann::json& a) {
    return Eigen::Quaterniond(a[0].get<double>(), a[1].get<double>(), a[2].get<double>(), a[3].get<double>());
  };
  const double angle = quat(plain.at("equilibrium").at("wrist").at("quaternion"))
                           .angularDistance(quat(moved.at("equilibrium").at("wrist").at("quaternion")));
  EXPECT_NEAR(angle, M_PI / 180.0, 1e-5);
  EXPECT_EQ(run(base + " --wrist-error -1 --out " + (dir / "bad.json")), 2);
  EXPECT_FALSE(fs::exists(dir / "bad.json"));
}

TEST(ExecuteCli, BadUsageAndBadFiles) {
  TempDir dir;
  basin::formats::GraspPlan plan;
  plan.grasps.push_back(basin::sim::test::saucepan_handle_grasp());
  basin::formats::save_grasp_plan(dir / "plan.json", plan);
  const std::string out = dir / "trial.json";
  EXPECT_EQ(run("execute --grasp " + (dir / "plan.json") + " --index 3 --object saucepan --out " + out), 2);
  EXPECT_EQ(run("execute --grasp " + (dir / "plan.json") + " --object nosuchthing --out " + out), 2);
  EXPECT_EQ(run("execute --grasp " + (dir / "plan.json") + " --out " + out), 2);  // no object
  // --time-step: positive and below the joints' stability bound (2.36 ms for the SoftHand).
  EXPECT_EQ(run("execute --grasp " + (dir / "plan.json") + " --object saucepan --time-step 0.003 --out " + out), 2);
  EXPECT_EQ(run("execute --grasp " + (dir / "plan.json") + " --object saucepan --time-step 0 --out " + out), 2);
  EXPECT_EQ(run("execute --grasp " + (dir / "missing.json") + " --object saucepan --out " + out), 1);
  basin::write_file_atomic(dir / "v2.json", R"({"format_version": 2, "grasps": []})");
  EXPECT_EQ(run("execute --grasp " + (dir / "v2.json") + " --object saucepan --out " + out), 1);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

// `basin execute` end to end: a good plan gives trial.json and the CSV; bad usage exits 2,
// bad files exit 1, and nothing is left half-written.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "basin/core/io.hpp"
#include "basin/sim/grasp_plan.hpp"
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
  basin::sim::GraspPlan plan;
  plan.grasps.push_back(basin::sim::test::saucepan_handle_grasp());
  basin::sim::save_grasp_plan(dir / "plan.json", plan);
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
  EXPECT_GT(rows, 400);  // 5 s every 10 ms
}

TEST(ExecuteCli, BadUsageAndBadFiles) {
  TempDir dir;
  basin::sim::GraspPlan plan;
  plan.grasps.push_back(basin::sim::test::saucepan_handle_grasp());
  basin::sim::save_grasp_plan(dir / "plan.json", plan);
  const std::string out = dir / "trial.json";
  EXPECT_EQ(run("execute --grasp " + (dir / "plan.json") + " --index 3 --object saucepan --out " + out), 2);
  EXPECT_EQ(run("execute --grasp " + (dir / "plan.json") + " --object nosuchthing --out " + out), 2);
  EXPECT_EQ(run("execute --grasp " + (dir / "plan.json") + " --out " + out), 2);  // no object
  EXPECT_EQ(run("execute --grasp " + (dir / "missing.json") + " --object saucepan --out " + out), 1);
  basin::write_file_atomic(dir / "v2.json", R"({"format_version": 2, "grasps": []})");
  EXPECT_EQ(run("execute --grasp " + (dir / "v2.json") + " --object saucepan --out " + out), 1);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace

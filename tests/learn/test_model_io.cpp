// Learned-model files and trajectory resampling.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/core/rng.hpp"
#include "basin/learn/grasp_model.hpp"

namespace basin::learn {
namespace {

namespace fs = std::filesystem;

std::string scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("basin_test_learn_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

Pose random_pose(Rng& rng) {
  return Pose(Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()) * 0.1,
              Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized());
}

GraspModels synthetic_models() {
  Rng rng(8);
  GraspModels m;
  m.hand = "toy";
  m.joint_names = {"a", "b", "c"};
  m.link_names = {"wrist", "palm", "tip"};
  for (const char* name : {"rim", "pinch"}) {
    TypeModel t;
    t.name = name;
    for (int e = 0; e < 2; ++e) {
      ExampleModel ex;
      ex.index = e;
      ex.object = "colander";
      ex.object_T_wrist = random_pose(rng);
      ex.configuration = Eigen::Vector3d(rng.uniform(), rng.uniform(), rng.uniform());
      ex.motor = 0.9;
      std::vector<density::Feature> kernels;
      std::vector<double> weights;
      for (int k = 0; k < 50; ++k) {
        kernels.push_back({random_pose(rng), Eigen::Vector2d(rng.normal() * 10, rng.normal() * 10)});
        weights.push_back(rng.uniform(0.05, 1.0));
      }
      ex.contact_models.push_back(ContactModel{2, "tip", 50, weights, density::FeatureDensity(kernels, weights, density::Bandwidth{0.005, 200, 3.3})});
      ReachTrajectory r;
      r.duration = 1.5;
      for (int k = 0; k < 5; ++k) {
        r.final_T_wrist.push_back(random_pose(rng));
        r.configuration.push_back(Eigen::Vector3d(rng.uniform(), rng.uniform(), rng.uniform()));
        r.motor.push_back(0.2 * k);
      }
      ex.trajectories.push_back(r);
      t.examples.push_back(std::move(ex));
    }
    m.types.push_back(std::move(t));
  }
  return m;
}

TEST(ModelFile, RoundTripsExactly) {
  const std::string dir = scratch("roundtrip");
  const GraspModels a = synthetic_models();
  save_models(dir + "/models.json", a);
  const GraspModels b = load_models(dir + "/models.json");
  ASSERT_EQ(b.types.size(), a.types.size());
  EXPECT_EQ(b.joint_names, a.joint_names);
  EXPECT_EQ(b.options.contact.effective_lambda(), a.options.contact.effective_lambda());
  for (std::size_t t = 0; t < a.types.size(); ++t)
    for (std::size_t e = 0; e < a.types[t].examples.size(); ++e) {
      const ExampleModel& x = a.types[t].examples[e];
      const ExampleModel& y = b.types[t].examples[e];
      EXPECT_EQ(x.object_T_wrist.position, y.object_T_wrist.position);
      EXPECT_EQ(x.object_T_wrist.rotation.coeffs(), y.object_T_wrist.rotation.coeffs());
      EXPECT_EQ(x.configuration, y.configuration);
      const auto& cx = x.contact_models[0].density;
      const auto& cy = y.contact_models[0].density;
      ASSERT_EQ(cx.size(), cy.size());
      for (std::size_t k = 0; k < cx.size(); ++k) {
        EXPECT_EQ(cx.kernels()[k].pose.position, cy.kernels()[k].pose.position);
        EXPECT_EQ(cx.kernels()[k].r, cy.kernels()[k].r);
        EXPECT_EQ(cx.weights()[k], cy.weights()[k]);  // bit for bit
      }
      EXPECT_EQ(cx.bandwidth().descriptor, cy.bandwidth().descriptor);
      density::Feature q = cx.kernels()[3];
      EXPECT_EQ(cx.log_pdf(q), cy.log_pdf(q));
      EXPECT_EQ(x.trajectories[0].motor, y.trajectories[0].motor);
      EXPECT_EQ(x.trajectories[0].configuration[4], y.trajectories[0].configuration[4]);
    }
  // Saving the reloaded models gives the same bytes.
  save_models(dir + "/again.json", b);
  EXPECT_EQ(read_file(dir + "/models.json"), read_file(dir + "/again.json"));
}

TEST(ModelFile, RefusesOtherVersionsAndDamagedFiles) {
  const std::string dir = scratch("bad");
  save_models(dir + "/models.json", synthetic_models());
  const std::string good = read_file(dir + "/models.json");
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    write_file_atomic(dir + "/bad.json", text);
    try {
      load_models(dir + "/bad.json");
      ADD_FAILURE() << "no error for " << needle;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
  };
  std::string v2 = good;
  v2.replace(v2.find("\"format_version\":1"), 18, "\"format_version\":2");
  expect_error(v2, "format_version 2");
  expect_error(good.substr(0, good.size() / 2), "not valid JSON");
  expect_error("", "empty");
  std::string nan_config = good;
  const std::size_t at = nan_config.find("\"configuration\":[") + 17;
  nan_config.insert(at, "\"x\",");
  expect_error(nan_config, "configuration");
  std::string bad_link = good;
  bad_link.replace(bad_link.find("\"link\":\"tip\""), 12, "\"link\":\"toe\"");
  expect_error(bad_link, "unknown link 'toe'");
  // A grasp type with no examples, and a file with no types at all.
  std::string empty_type = good;
  const std::size_t ex = empty_type.find("\"examples\":[");
  const std::size_t end = empty_type.find("],\"name\":\"rim\"");
  ASSERT_NE(ex, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  empty_type.replace(ex, end + 1 - ex, "\"examples\":[]");
  expect_error(empty_type, "grasp type 'rim' has no examples");
  std::string not_bool = good;
  not_bool.replace(not_bool.find("\"symmetrise_half_turn\":true"), 27, "\"symmetrise_half_turn\":3");
  expect_error(not_bool, "options.contact.symmetrise_half_turn: expected true or false, got 3");
  std::string no_types = good;
  no_types.replace(no_types.find("\"types\":["), 9, "\"types\":[],\"x\":[");
  expect_error(no_types, "no grasp types");
  EXPECT_THROW(load_models(dir + "/missing.json"), FileError);
}

TEST(Resample, HitsEndpointsAndInterpolatesLinearly) {
  // A trajectory moving at constant speed along x and turning uniformly about z: equal
  // time fractions must give equal steps.
  std::vector<double> t = {0.0, 0.3, 1.0, 2.0};
  std::vector<Pose> poses;
  std::vector<Eigen::VectorXd> q;
  std::vector<double> m;
  for (double ti : t) {
    poses.emplace_back(Eigen::Vector3d(ti, 0, 0), Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * ti, Eigen::Vector3d::UnitZ())));
    q.push_back(Eigen::Vector2d(ti, 2 * ti));
    m.push_back(0.5 * ti);
  }
  const ReachTrajectory r = resample_trajectory(t, poses, q, m, 5);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_DOUBLE_EQ(r.duration, 2.0);
  for (int k = 0; k < 5; ++k) {
    const double tk = 0.5 * k;
    EXPECT_NEAR(r.final_T_wrist[k].position.x(), tk, 1e-12);
    EXPECT_NEAR(rotation_angle(r.final_T_wrist[k].rotation, Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * tk, Eigen::Vector3d::UnitZ()))), 0.0, 1e-9);
    EXPECT_NEAR(r.configuration[k][1], 2 * tk, 1e-12);
    EXPECT_NEAR(r.motor[k], 0.5 * tk, 1e-12);
  }
  EXPECT_EQ(r.final_T_wrist.back().position, poses.back().position);
  EXPECT_THROW(resample_trajectory({0, 0}, {Pose(), Pose()}, {q[0], q[0]}, {0, 0}, 5), std::invalid_argument);
  EXPECT_THROW(resample_trajectory(t, poses, q, m, 1), std::invalid_argument);
  EXPECT_THROW(resample_trajectory(t, poses, q, {0, 1}, 5), std::invalid_argument);
}

}  // namespace
}  // namespace basin::learn

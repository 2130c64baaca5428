// Scenes (pictures of the trials): the subsample, the simplified mesh, the file names, an
// inferred trial's scene and file, the observer of the random baseline.
#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "basin/eval/scene.hpp"
#include "basin/hand/geometry.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/hand/synergy.hpp"
#include "basin/learn/learner.hpp"
#include "experiment_fixtures.hpp"

namespace basin::eval {
namespace {

TEST(Scene, SubsampleIsEvenDeterministicAndASubset) {
  EXPECT_EQ(subsample_indices(5, 10), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  for (std::size_t n : {3001u, 5491u, 15281u}) {
    const std::vector<std::size_t> idx = subsample_indices(n, 3000);
    ASSERT_EQ(idx.size(), 3000u);
    EXPECT_EQ(idx.front(), 0u);
    EXPECT_LT(idx.back(), n);
    for (std::size_t i = 1; i < idx.size(); ++i) EXPECT_LT(idx[i - 1], idx[i]);
    // Even: consecutive gaps differ by at most one (floor(i n / m) steps by floor or ceil of n/m).
    const std::size_t lo = n / 3000;
    for (std::size_t i = 1; i < idx.size(); ++i) {
      EXPECT_GE(idx[i] - idx[i - 1], lo);
      EXPECT_LE(idx[i] - idx[i - 1], lo + 1);
    }
    EXPECT_EQ(idx, subsample_indices(n, 3000));
  }
  EXPECT_THROW(subsample_indices(10, 0), std::invalid_argument);
}

TEST(Scene, SimplifiedMeshIsSmallValidAndInsideTheOriginal) {
  const cloud::TriangleMesh mesh = objects::world_mesh(objects::make_object("jar"));  // 3 936 triangles
  ASSERT_GT(mesh.triangles.size(), 1500u);
  const cloud::TriangleMesh small = simplify_mesh(mesh, 1500);
  EXPECT_LE(small.triangles.size(), 1500u);
  EXPECT_GT(small.triangles.size(), 100u);
  const Eigen::Vector3d lo = mesh.min_corner(), hi = mesh.max_corner();
  for (const Eigen::Vector3d& v : small.vertices) {
    EXPECT_TRUE((v.array() >= lo.array() - 1e-12).all() && (v.array() <= hi.array() + 1e-12).all());
  }
  std::vector<int> used(small.vertices.size(), 0);
  for (const Eigen::Vector3i& t : small.triangles) {
    EXPECT_TRUE(t.x() != t.y() && t.y() != t.z() && t.x() != t.z());
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(t[k], 0);
      ASSERT_LT(t[k], static_cast<int>(small.vertices.size()));
      used[static_cast<std::size_t>(t[k])] = 1;
    }
  }
  for (int u : used) EXPECT_EQ(u, 1);  // no unused vertex
  // Deterministic, and a mesh already small enough is returned as it is.
  const cloud::TriangleMesh again = simplify_mesh(mesh, 1500);
  EXPECT_EQ(again.triangles, small.triangles);
  EXPECT_EQ(again.vertices, small.vertices);
  EXPECT_EQ(simplify_mesh(small, 1500).vertices, small.vertices);
}

TEST(Scene, FileNamesAreSafe) {
  EXPECT_EQ(scene_file_name("jug", 0), "jug__p0.json");
  EXPECT_EQ(scene_file_name("scans/my mug (2).obj", 3), "my_mug__2_.obj__p3.json");
}

hand::HandMesh mesh_at(const hand::HandModel& hand, const Pose& wrist, const Eigen::VectorXd& q, int segments) {
  hand::HandData data(hand);
  hand::forward_kinematics(hand, data, wrist, q);
  return hand::collision_mesh(hand, data, segments);
}

void expect_file_matches_mesh(const nlohmann::json& j, const hand::HandMesh& m) {
  const auto& v = j.at("vertices");
  const auto& t = j.at("triangles");
  ASSERT_EQ(v.size(), 3 * m.vertices.size());
  ASSERT_EQ(t.size(), 3 * m.triangles.size());
  ASSERT_EQ(j.at("triangle_link").size(), m.triangle_link.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(v[3 * i + k].get<double>(), m.vertices[i][k], 0.5e-4 + 1e-12);  // 0.1 mm rounding
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(t[3 * i + k].get<int>(), m.triangles[i][k]);
}

// A small inferred trial on the cup: the detail changes nothing in the record; the scene's
// predicted mesh is exactly the collision mesh at the ranked grasp's wrist pose and
// configuration, its simulated one at the trial's equilibrium; the cloud subsample is
// deterministic and a subset of the cloud; the file holds the same, rounded to 0.1 mm.
TEST(Scene, InferredTrialSceneIsConsistent) {
  const hand::HandModel hand = hand::HandModel::softhand();
  const learn::GraspModels models = learn::learn_models(std::string(BASIN_DATA_DIR) + "/demos", hand);
  EvaluationOptions o;
  o.infer.seeds = 150;
  o.infer.steps = 60;
  o.infer.query.kernels = 2000;
  o.infer.top = 1;
  o.trial.disturbances = false;
  o.seed = 2;
  const objects::Object cup = objects::make_object("cup");
  TrialDetail detail;
  const TrialRecord with = run_placement(models, hand, cup, 0, o, {}, &detail);
  const TrialRecord without = run_placement(models, hand, cup, 0, o);
  auto untimed = [](TrialRecord r) {
    r.infer_s = r.trial_s = r.judge_s = 0.0;
    return records_csv({r});
  };
  EXPECT_EQ(untimed(with), untimed(without))
      << "the detail must not change the record (wall times aside)";
  ASSERT_TRUE(detail.executed) << with.reason;
  EXPECT_EQ(detail.planner, "inference");
  EXPECT_EQ(detail.cloud.points.size(), with.cloud_points);

  SceneOptions so;
  so.max_cloud_points = 700;  // fewer than the cloud, so the subsample is exercised
  ASSERT_GT(detail.cloud.points.size(), so.max_cloud_points);
  const Scene s = make_scene(hand, with, detail, o.seed, so);
  EXPECT_EQ(s.predicted_world_T_wrist.position, detail.world_T_wrist.position);
  EXPECT_EQ(s.predicted_configuration, hand.clamp(detail.configuration));
  const hand::HandMesh predicted = mesh_at(hand, detail.world_T_wrist, hand.clamp(detail.configuration), so.hand_segments);
  EXPECT_EQ(s.predicted_hand.vertices, predicted.vertices);
  EXPECT_EQ(s.predicted_hand.triangles, predicted.triangles);
  EXPECT_EQ(s.predicted_hand.triangle_link, predicted.triangle_link);
  ASSERT_TRUE(detail.trial.equilibrium.valid) << with.reason;
  EXPECT_EQ(s.simulated_state, "equilibrium");
  const hand::HandMesh simulated = mesh_at(hand, detail.trial.equilibrium.world_T_wrist,
                                           hand.clamp(detail.trial.equilibrium.configuration), so.hand_segments);
  EXPECT_EQ(s.simulated_hand.vertices, simulated.vertices);
  // The cloud: an even subsample, each point one of the cloud's, the same every time.
  ASSERT_EQ(s.cloud.size(), so.max_cloud_points);
  EXPECT_EQ(s.cloud_indices, subsample_indices(detail.cloud.points.size(), so.max_cloud_points));
  for (std::size_t i = 0; i < s.cloud.size(); ++i) ASSERT_EQ(s.cloud[i], detail.cloud.points[s.cloud_indices[i]]);
  EXPECT_EQ(make_scene(hand, with, detail, o.seed, so).cloud, s.cloud);
  EXPECT_EQ(s.grasp_type, with.grasp_type);
  EXPECT_EQ(s.success_lift, with.success_lift);

  // The file.
  const std::string text = scene_json(s, hand);
  EXPECT_LT(text.size(), 150000u);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("format_version"), 1);
  EXPECT_EQ(j.at("object"), "cup");
  EXPECT_EQ(j.at("seed"), 2);
  EXPECT_EQ(j.at("cloud").at("points_total"), detail.cloud.points.size());
  ASSERT_EQ(j.at("cloud").at("points").size(), 3 * s.cloud.size());
  for (std::size_t i = 0; i < s.cloud.size(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(j["cloud"]["points"][3 * i + k].get<double>(), s.cloud[i][k], 0.5e-4 + 1e-12);
  expect_file_matches_mesh(j.at("grasp").at("hand_mesh"), predicted);
  expect_file_matches_mesh(j.at("simulated").at("hand_mesh"), simulated);
  EXPECT_EQ(j.at("grasp").at("type"), with.grasp_type);
  EXPECT_EQ(j.at("verdict").at("success_lift"), with.success_lift);
  EXPECT_EQ(j.at("verdict").at("held"), with.held);
  EXPECT_EQ(j.at("verdict").at("reason"), with.reason);
  EXPECT_EQ(j.at("simulated").at("state"), "equilibrium");
  EXPECT_EQ(j.at("link_names").size(), static_cast<std::size_t>(hand.num_links()));
  const auto& ov = j.at("object_mesh").at("vertices");
  EXPECT_EQ(ov.size(), 3 * s.object_mesh.vertices.size());
  EXPECT_LE(j.at("object_mesh").at("triangles").size(), 3 * so.max_object_triangles);
}

// The random baseline through evaluate's observer: one call per trial with its own record;
// the predicted hand is the last wrist waypoint with the free-space closing of the last motor.
TEST(Scene, ObserverSeesEveryRandomTrial) {
  const hand::HandModel hand = hand::HandModel::softhand();
  const EvaluationOptions o = random_lift_options(5);
  std::vector<std::pair<TrialRecord, Scene>> seen;
  const auto records = evaluate(learn::GraspModels{}, hand, {objects::make_object("coffee_tin")}, o, {},
                                [&](const TrialRecord& r, const TrialDetail& d) {
                                  ASSERT_TRUE(d.executed);
                                  EXPECT_EQ(d.planner, "random");
                                  EXPECT_EQ(d.world_T_wrist.position, d.grasp.wrist_trajectory.back().world_T_wrist.position);
                                  EXPECT_EQ(d.configuration, hand::free_space_closing(hand, d.grasp.motor.back().sigma));
                                  seen.emplace_back(r, make_scene(hand, r, d, o.seed));
                                });
  ASSERT_EQ(seen.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(seen[k].first.placement, static_cast<int>(k));
    EXPECT_EQ(records_csv({seen[k].first}), records_csv({records[k]}));
    EXPECT_EQ(seen[k].second.planner, "random");
    EXPECT_FALSE(seen[k].second.simulated_state.empty());
    EXPECT_FALSE(seen[k].second.predicted_hand.triangles.empty());
  }
  // Placement 1 turns the object: the scene's rest pose is the placed one.
  EXPECT_EQ(seen[1].second.world_T_object_rest.position,
            place_object(objects::make_object("coffee_tin"), 1, o.seed).table_T_object.position);
}

}  // namespace
}  // namespace basin::eval

// The experiment layer: success intervals, placements, ablations, the random baseline.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "basin/core/rng.hpp"
#include "basin/eval/evaluation.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/learn/learner.hpp"
#include "basin/objects/proxy.hpp"
#include "basin/sim/grasp_plan.hpp"

namespace basin::eval {
namespace {

TEST(Wilson, MatchesTheClosedFormAndKnownValues) {
  // Known value: 12/15 at 95 % → [0.548, 0.930] (Wilson score interval).
  const Rate r = wilson(12, 15);
  EXPECT_NEAR(r.rate, 0.8, 1e-12);
  EXPECT_NEAR(r.low, 0.5481, 1e-3);
  EXPECT_NEAR(r.high, 0.9295, 1e-3);
  // Closed form at p = 0: [0, z²/(n + z²)].
  const double z = 1.959963984540054;
  const Rate zero = wilson(0, 15);
  EXPECT_DOUBLE_EQ(zero.low, 0.0);
  EXPECT_NEAR(zero.high, z * z / (15 + z * z), 1e-12);
  const Rate all = wilson(15, 15);
  EXPECT_NEAR(all.low, 15 / (15 + z * z), 1e-12);
  EXPECT_DOUBLE_EQ(all.high, 1.0);
  EXPECT_EQ(wilson(0, 0).trials, 0);
}

// Each rate counts its own outcome: four records with lift/strict/held set independently.
TEST(Wilson, EachRateCountsItsOwnOutcome) {
  std::vector<TrialRecord> rs(4);
  rs[0].success_lift = rs[0].success_strict = rs[0].held = true;
  rs[1].success_lift = rs[1].held = true;
  rs[2].held = true;
  const Rate lift = lift_rate(rs), strict = strict_rate(rs), held = held_rate(rs);
  EXPECT_EQ(lift.successes, 2);
  EXPECT_EQ(strict.successes, 1);
  EXPECT_EQ(held.successes, 3);
  EXPECT_EQ(held.trials, 4);
  EXPECT_DOUBLE_EQ(held.low, wilson(3, 4).low);
}

TEST(Placement, ZeroIsTheRestPoseOthersAreSeededTurnsAndShifts) {
  const objects::Object mug = objects::make_object("mug_round");
  double az = -1;
  Eigen::Vector2d shift;
  const objects::Object p0 = place_object(mug, 0, 7, &az, &shift);
  EXPECT_EQ(az, 0.0);
  EXPECT_EQ(p0.table_T_object.position, mug.table_T_object.position);
  const objects::Object p1 = place_object(mug, 1, 7, &az, &shift);
  const objects::Object p1_again = place_object(mug, 1, 7);
  EXPECT_EQ(p1.table_T_object.position, p1_again.table_T_object.position);
  EXPECT_EQ(p1.table_T_object.rotation.coeffs(), p1_again.table_T_object.rotation.coeffs());
  EXPECT_LE(shift.cwiseAbs().maxCoeff(), 0.02);
  EXPECT_GE(az, 0.0);
  EXPECT_LT(az, 360.0);
  // A turn about the vertical keeps the object on the table.
  EXPECT_NEAR(p1.table_T_object.position.z(), mug.table_T_object.position.z(), 1e-15);
  const Eigen::Vector3d up = p1.table_T_object.rotation * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(up.z(), 1.0, 1e-12);
  EXPECT_NE(place_object(mug, 1, 8).table_T_object.position, p1.table_T_object.position);
}

TEST(RandomGrasp, FacesTheCloudCentreFromAboveTheTableWithinReach) {
  const hand::HandModel hand = hand::HandModel::softhand();
  cloud::PointCloud cloud;
  for (int i = 0; i < 100; ++i) cloud.points.emplace_back(0.1 + 0.001 * i, -0.05, 0.02 + 0.001 * i);
  const Eigen::Vector3d centre(0.1495, -0.05, 0.0695);
  Rng rng(3);
  for (int k = 0; k < 50; ++k) {
    const sim::Grasp g = random_grasp(hand, cloud, rng);
    ASSERT_EQ(g.wrist_trajectory.size(), 2u);
    const Pose wrist_T_palm = hand::wrist_T_link(hand, hand.palm_link(), Eigen::VectorXd::Zero(hand.num_dofs()));
    const Pose world_T_palm = g.wrist_trajectory.back().world_T_wrist * wrist_T_palm;
    const Eigen::Vector3d to_centre = centre - world_T_palm.position;
    EXPECT_GE(to_centre.norm(), 0.08 - 1e-9);
    EXPECT_LE(to_centre.norm(), 0.12 + 1e-9);
    // The palm normal (+x) points at the centre; the hand is above the centre's horizontal.
    EXPECT_GT((world_T_palm.rotation * Eigen::Vector3d::UnitX()).dot(to_centre.normalized()), 1 - 1e-9);
    EXPECT_GT(world_T_palm.position.z(), centre.z());
  }
  EXPECT_THROW(random_grasp(hand, cloud::PointCloud{}, rng), std::invalid_argument);
}

TEST(Ablations, KeepOneTrajectoryOrOneExample) {
  learn::GraspModels m;
  for (int t = 0; t < 2; ++t) {
    learn::TypeModel type;
    type.name = t ? "rim" : "handle";
    for (int e = 0; e < 3; ++e) {
      learn::ExampleModel ex;
      ex.index = e;
      ex.trajectories.resize(10);
      type.examples.push_back(ex);
    }
    m.types.push_back(type);
  }
  const learn::GraspModels one_traj = single_trajectory(m);
  const learn::GraspModels one_ex = single_example(m);
  for (std::size_t t = 0; t < 2; ++t) {
    EXPECT_EQ(one_traj.types[t].examples.size(), 3u);
    for (const auto& e : one_traj.types[t].examples) EXPECT_EQ(e.trajectories.size(), 1u);
    ASSERT_EQ(one_ex.types[t].examples.size(), 1u);
    EXPECT_EQ(one_ex.types[t].examples[0].index, 0);
    EXPECT_EQ(one_ex.types[t].examples[0].trajectories.size(), 10u);
  }
}

TEST(Records, CsvHasTheDocumentedHeaderAndQuotesReasons) {
  TrialRecord r;
  r.object = "jug";
  r.reason = "moved 0.2 m, then \"dropped\"";
  const std::string csv = records_csv({r});
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "object,placement,azimuth_deg,shift_x_m,shift_y_m,coverage,cloud_points,grasps,grasp_type,example,likelihood,"
            "success_lift,success_strict,displacement_m,rotation_deg,reason,infer_s,trial_s,held,seat_displacement_m,"
            "seat_rotation_deg,rank,proxy_tried,proxy_lifted,verify_s,refined,refine_tried");
  EXPECT_NE(csv.find("\"moved 0.2 m, then \"\"dropped\"\"\""), std::string::npos);
}

}  // namespace
}  // namespace basin::eval

namespace basin::eval {
namespace {

// Issue check: a training grasp transferred back to its own training object scores near the
// top and succeeds in simulation. The saucepan (handle grasps' training object), one default
// view, 3 000 seeds per type: the best grasp must be a handle grasp and it must hold.
// With the selection per type: with the paper's selection across types (the default) the
// best grasp is a handle grasp too, but at 3 000 seeds it moved 20-37 cm at seeds 1-3, and
// at 10 000 seeds it held at 3 of seeds 1-4 (per type: 6 of 6; docs/decisions.md), so a
// single trial of it is not a property to assert.
TEST(Transfer, TheSaucepanGetsAHandleGraspThatHolds) {
  const hand::HandModel hand = hand::HandModel::softhand();
  const learn::GraspModels models = learn::learn_models(std::string(BASIN_DATA_DIR) + "/demos", hand);
  EvaluationOptions o;
  o.infer.select_across_types = false;
  o.infer.seeds = 3000;
  o.trial.disturbances = false;
  o.seed = 1;
  const TrialRecord r = run_placement(models, hand, objects::make_object("saucepan"), 0, o);
  EXPECT_EQ(r.grasp_type, "handle");
  EXPECT_TRUE(r.success_lift) << r.reason;
}

}  // namespace
}  // namespace basin::eval

// --- scenes (pictures of the trials) ---------------------------------------------------------

#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "basin/core/io.hpp"
#include "basin/hand/geometry.hpp"
#include "basin/hand/synergy.hpp"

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
    r.infer_s = r.trial_s = 0.0;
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
// Two placements per object of the random baseline, lift test only: a cheap evaluate.
EvaluationOptions random_lift_options(std::uint64_t seed) {
  EvaluationOptions o;
  o.planner = Planner::kRandom;
  o.placements = 2;
  o.trial.disturbances = false;
  o.seed = seed;
  return o;
}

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

// The error of execution: the executed plan is the planned one moved by exactly the error's
// size; sensing and planning do not change; the seed picks another draw; none is the default.
TEST(Evaluate, WristErrorMovesTheExecutedPlanOnly) {
  const hand::HandModel hand = hand::HandModel::softhand();
  const std::vector<objects::Object> objs{objects::make_object("coffee_tin")};
  auto run = [&](double metres, double radians, std::uint64_t seed, std::vector<sim::Grasp>* executed) {
    EvaluationOptions o = random_lift_options(3);
    o.placements = 1;
    o.wrist_error_m = metres;
    o.wrist_error_rad = radians;
    o.wrist_error_seed = seed;
    return evaluate(learn::GraspModels{}, hand, objs, o, {},
                    [&](const TrialRecord&, const TrialDetail& d) { executed->push_back(d.grasp); });
  };
  std::vector<sim::Grasp> plain, none, moved, moved_again, other;
  const auto r_plain = run(0.0, 0.0, 1, &plain);
  const auto r_none = run(0.0, 0.0, 9, &none);  // no error: the seed does nothing
  run(0.002, 0.0175, 1, &moved);
  run(0.002, 0.0175, 1, &moved_again);
  run(0.002, 0.0175, 2, &other);
  EXPECT_EQ(records_csv(r_plain).substr(0, 200), records_csv(r_none).substr(0, 200));
  EXPECT_EQ(r_plain[0].success_lift, r_none[0].success_lift);
  EXPECT_EQ(r_plain[0].displacement_m, r_none[0].displacement_m);
  const Pose& planned = plain[0].wrist_trajectory.back().world_T_wrist;
  const Pose& executed = moved[0].wrist_trajectory.back().world_T_wrist;
  EXPECT_EQ(planned.position, none[0].wrist_trajectory.back().world_T_wrist.position);
  EXPECT_NEAR((executed.position - planned.position).norm(), 0.002, 1e-12);
  EXPECT_NEAR(executed.rotation.angularDistance(planned.rotation), 0.0175, 1e-9);
  EXPECT_EQ(executed.position, moved_again[0].wrist_trajectory.back().world_T_wrist.position);
  const Pose& drawn = other[0].wrist_trajectory.back().world_T_wrist;
  EXPECT_NEAR((drawn.position - planned.position).norm(), 0.002, 1e-12);
  EXPECT_GT((drawn.position - executed.position).norm(), 1e-4);  // another direction
  EvaluationOptions bad = random_lift_options(3);
  bad.wrist_error_m = -0.001;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.wrist_error_m = 0.0;
  bad.wrist_error_rad = std::nan("");
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// Inferred trials at a small workload (200 seeds a type, 1 000 query kernels, 20 annealing
// steps, one selection step) and a short lift test: seconds a trial, for tests of the loop.
EvaluationOptions small_inference_options(int placements) {
  EvaluationOptions o;
  o.infer.seeds = 200;
  o.infer.query.kernels = 1000;
  o.infer.steps = 20;
  o.infer.selection_steps = {1};
  o.trial.disturbances = false;
  o.trial.hold_duration = 0.2;
  o.trial.lift_duration = 0.2;
  o.placements = placements;
  return o;
}

// The verification step (verify_top): the executed grasp is the first of the ranked grasps
// that lifts the proxy guessed from the trial's cloud, else the best. Checked against the
// same trials without it (inference is the same, so the ranking is) and against the proxy
// rebuilt here from the trial's own cloud: the executed grasp lifts it when the record says
// so, and the unverified best does not when a lower-ranked grasp was chosen. The proxy is
// made with the size-aware mass prior (EvaluationOptions::proxy, --proxy-mass size), so the
// bit-for-bit agreement of the audit's proxy column with the body rebuilt here also shows that
// the verification and the audit build their proxy with the options given.
TEST(Evaluate, VerificationExecutesTheFirstGraspThatLiftsTheProxy) {
  const hand::HandModel hand = hand::HandModel::softhand();
  EvaluationOptions o = small_inference_options(3);
  o.infer.top = 4;
  const learn::GraspModels models = learn::learn_models(std::string(BASIN_DATA_DIR) + "/demos", hand);
  const std::vector<objects::Object> objs = {objects::make_object("tumbler")};
  std::vector<TrialDetail> plain_detail, verified_detail;
  const std::vector<TrialRecord> plain =
      evaluate(models, hand, objs, o, {}, [&](const TrialRecord&, const TrialDetail& d) { plain_detail.push_back(d); });
  o.verify_top = 3;
  o.proxy.areal_density = objects::kDevMassCoefficient;
  o.proxy.mass_exponent = objects::kDevMassExponent;
  o.audit_top = 3;  // the candidate audit rides along: it must change nothing and agree with the choice
  const std::vector<TrialRecord> verified =
      evaluate(models, hand, objs, o, {}, [&](const TrialRecord&, const TrialDetail& d) { verified_detail.push_back(d); });
  ASSERT_EQ(verified.size(), 3u);
  sim::TrialOptions lift = o.trial;
  lift.record_interval = 0.0;
  int moved_down = 0;
  EXPECT_TRUE(plain[0].candidates.empty());
  for (std::size_t i = 0; i < verified.size(); ++i) {
    const TrialRecord &p = plain[i], &v = verified[i];
    SCOPED_TRACE(v.object + " placement " + std::to_string(v.placement));
    ASSERT_FALSE(v.grasp_type.empty());
    EXPECT_EQ(p.rank, 0);
    EXPECT_EQ(p.proxy_tried, 0);
    EXPECT_EQ(v.grasps, p.grasps);
    ASSERT_GE(v.proxy_tried, 1);
    EXPECT_LE(v.proxy_tried, 3);
    if (v.proxy_lifted) {
      EXPECT_EQ(v.rank, v.proxy_tried - 1);  // it stops at the first that lifts
    } else {
      EXPECT_EQ(v.rank, 0);
      EXPECT_EQ(v.proxy_tried, std::min<int>(3, static_cast<int>(v.grasps)));
    }
    const objects::Object proxy = objects::proxy_from_cloud(verified_detail[i].cloud, o.proxy);
    EXPECT_NE(proxy.mass_kg, objects::proxy_from_cloud(verified_detail[i].cloud).mass_kg);
    const sim::TrialResult on_proxy = sim::run_trial(hand, proxy, verified_detail[i].grasp, lift);
    EXPECT_EQ(on_proxy.success_lift, v.proxy_lifted == 1);
    // The audit: one row per ranked grasp (up to 3); the first-lift rule on its proxy column
    // is the verification's choice; its object column at the executed rank is the executed
    // trial itself (this fixture's trial has no disturbances), to the bit.
    ASSERT_EQ(v.candidates.size(), std::min<std::size_t>(3, v.grasps));
    int first_lift = -1;
    for (std::size_t r = 0; r < v.candidates.size(); ++r) {
      const CandidateRecord& c = v.candidates[r];
      EXPECT_EQ(c.rank, static_cast<int>(r));
      EXPECT_TRUE(c.proxy_made);
      if (c.proxy.lift && first_lift < 0) first_lift = c.rank;
    }
    EXPECT_EQ(first_lift < 0 ? 0 : first_lift, v.rank);
    EXPECT_EQ(first_lift >= 0, v.proxy_lifted == 1);
    const CandidateRecord& executed = v.candidates[static_cast<std::size_t>(v.rank)];
    EXPECT_EQ(executed.grasp_type, v.grasp_type);
    EXPECT_EQ(executed.likelihood, v.likelihood);
    EXPECT_EQ(executed.object.lift, v.success_lift);
    EXPECT_EQ(executed.object.held, v.held);
    if (std::isfinite(v.displacement_m)) {
      EXPECT_EQ(executed.object.displacement_m, v.displacement_m);
    }
    // its proxy column against the proxy rebuilt here from the cloud (an independent run)
    EXPECT_EQ(executed.proxy.lift, on_proxy.success_lift);
    if (std::isfinite(on_proxy.displacement_m)) {
      EXPECT_EQ(executed.proxy.displacement_m, on_proxy.displacement_m);
    }
    if (v.rank == 0) {
      EXPECT_EQ(v.likelihood, p.likelihood);
      EXPECT_EQ(v.success_lift, p.success_lift);  // the same grasp, executed the same way
    } else {
      ++moved_down;
      EXPECT_LE(v.likelihood, p.likelihood);
      EXPECT_FALSE(sim::run_trial(hand, proxy, plain_detail[i].grasp, lift).success_lift);
    }
  }
  EXPECT_GE(moved_down, 1) << "no trial of this fixture chose below the best: the choice is not exercised";
  // audit.csv: a header and one row per candidate, the executed one marked
  const std::string csv = audit_csv(verified);
  std::size_t rows = 0, marked = 0;
  for (const TrialRecord& v : verified) rows += v.candidates.size();
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "object,placement,rank,executed,grasp_type,example,likelihood,proxy_made,proxy_lift,proxy_held,"
                  "proxy_displacement_m,proxy_rotation_deg,object_lift,object_held,object_displacement_m,"
                  "object_rotation_deg");
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    ++n;
    std::vector<std::string> cells;
    std::stringstream cs(line);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    if (cells.size() > 3 && cells[3] == "1") ++marked;
  }
  EXPECT_EQ(n, rows);
  EXPECT_EQ(marked, verified.size());
  o.audit_top = -1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.audit_top = 2;
  o.planner = Planner::kRandom;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.planner = Planner::kInference;
  o.replay_plans = "plans";
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.replay_plans.clear();
  o.audit_top = 0;
  o.verify_top = -1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

// The choice rule restated as a brute force over a table of outcomes (table[i][j]: grasp i's
// trial j): the grasps tried are the prefix up to the first that lifts every time (with a
// margin m > 0: every time, within m); among them the highest score wins, then (m > 0) the
// smallest worst margin, then the better rank.
ProxyChoice brute_force_choice(const std::vector<std::vector<ProxyTrial>>& table, double m) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<int> score;
  std::vector<double> worst;
  ProxyChoice c;
  for (const auto& row : table) {
    int s = 0;
    double w = 0;
    for (const ProxyTrial& t : row) {
      s += t.lift;
      w = std::max(w, t.lift ? t.margin : inf);
    }
    score.push_back(s);
    worst.push_back(w);
    c.tried += static_cast<int>(row.size());
    if (s == static_cast<int>(row.size()) && (m <= 0 || w < m)) break;
  }
  for (std::size_t i = 0; i < score.size(); ++i) {
    if (score[i] == 0) continue;
    const bool better = !c.index || score[i] > c.score || (m > 0 && score[i] == c.score && worst[i] < c.margin);
    if (better) {
      c.index = i;
      c.score = score[i];
      c.margin = worst[i];
    }
  }
  return c;
}

// choose_by_trials against the brute force on 4000 random outcome tables (1-5 grasps, 1-3
// trials each, margins from a few values so that ties occur), at margins 0, 0.4, 0.5, 1: the
// same choice, score and margin, its calls in order, and with a margin never more trials.
TEST(Verification, ChoiceRuleMatchesTheBruteForceOnRandomTables) {
  Rng rng(2025);
  const double margins[] = {0.1, 0.3, 0.5, 0.5, 0.7, 0.95};  // repeated values make ties
  int stopped_by_margin = 0, moved_by_margin = 0, skipped = 0, skipped_plain = 0;
  for (int n = 0; n < 4000; ++n) {
    const std::size_t k = 1 + rng.index(5);
    const int per = 1 + static_cast<int>(rng.index(3));
    std::vector<std::vector<ProxyTrial>> table(k, std::vector<ProxyTrial>(static_cast<std::size_t>(per)));
    for (auto& row : table)
      for (ProxyTrial& t : row) {
        t.lift = rng.uniform() < 0.7;
        t.margin = t.lift ? margins[rng.index(6)] : std::numeric_limits<double>::infinity();
      }
    for (double m : {0.0, 0.4, 0.5, 1.0}) {
      std::vector<std::pair<std::size_t, int>> calls;
      const ProxyChoice got = choose_by_trials(k, per, m, [&](std::size_t i, int j) {
        calls.emplace_back(i, j);
        return table[i][static_cast<std::size_t>(j)];
      });
      const ProxyChoice want = brute_force_choice(table, m);
      ASSERT_EQ(got.index, want.index) << "table " << n << ", margin " << m;
      EXPECT_EQ(got.score, want.score);
      EXPECT_EQ(got.tried, static_cast<int>(calls.size()));
      if (got.index) {
        EXPECT_EQ(got.margin, want.margin);
      } else {
        EXPECT_TRUE(std::isnan(got.margin));
      }
      // in order, grasp by grasp from its trial 0, trial by trial; a grasp's last trials may be
      // skipped once it can no longer be chosen (never the chosen one's)
      for (std::size_t c = 0; c < calls.size(); ++c) {
        const auto [i, j] = calls[c];
        if (c == 0 || i != calls[c - 1].first) {
          EXPECT_EQ(j, 0);
          if (c > 0) {
            EXPECT_EQ(i, calls[c - 1].first + 1);
          }
        } else {
          EXPECT_EQ(j, calls[c - 1].second + 1);
        }
      }
      EXPECT_LE(got.tried, want.tried);
      if (got.index) {  // the chosen grasp ran every trial
        EXPECT_EQ(std::count_if(calls.begin(), calls.end(), [&](const auto& c) { return c.first == *got.index; }), per);
      }
      skipped += got.tried < want.tried;
      skipped_plain += m == 0 && got.tried < want.tried;
      if (m == 0.5) {
        const ProxyChoice plain = brute_force_choice(table, 0.0);
        stopped_by_margin += want.tried > plain.tried;
        moved_by_margin += got.index != plain.index;
      }
    }
  }
  // the fixture exercises the margin: it searched on past a full score, and chose otherwise
  EXPECT_GT(stopped_by_margin, 100);
  EXPECT_GT(moved_by_margin, 100);
  EXPECT_GT(skipped, 100);
  EXPECT_GT(skipped_plain, 100);
}

// The robust verification (ProxyCheck::errors > 0): the choice against a brute-force
// oracle that scores every grasp itself (its planned trial plus its E error trials, the
// errors drawn from errors.split(rank) in order): the highest score wins, ties to the better
// rank, the trials stop at a full score, and `tried` counts them. A grasp far above the
// object (it closes in the air, score 0) is put first so that the choice has to move, and the
// ranked grasps follow in the order 1, 0, 2, where the first that lifts the proxy is not the
// one that lifts it most often (scores 0, 1, 2, 3 when written). The same measured outcomes
// then check the margin (ProxyCheck::margin) and the light copy (ProxyCheck::light) against
// brute_force_choice.
TEST(Verification, ChoosesTheGraspThatLiftsTheProxyMostOften) {
  const hand::HandModel hand = hand::HandModel::softhand();
  EvaluationOptions o = small_inference_options(1);
  o.infer.top = 4;
  const learn::GraspModels models = learn::learn_models(std::string(BASIN_DATA_DIR) + "/demos", hand);
  const objects::Object placed = place_object(objects::make_object("tumbler"), 0, 1);
  Rng sense_rng(1), plan_rng(2);
  const cloud::SensedCloud sensed =
      cloud::sense(objects::world_mesh(placed), objects::camera_looking_at(placed, o.camera), sense_rng);
  const infer::InferResult result = infer::infer(models, sensed.cloud, hand, o.infer, plan_rng);
  ASSERT_GE(result.grasps.size(), 3u);
  const sim::GraspPlan plan = infer::to_grasp_plan(result, hand, "tumbler", o.motor_profile);
  std::vector<sim::Grasp> grasps = {plan.grasps[0]};
  for (auto& w : grasps[0].wrist_trajectory) w.world_T_wrist.position.z() += 0.5;  // in the air
  for (std::size_t i : {1u, 0u, 2u}) grasps.push_back(plan.grasps[i]);
  const objects::Object proxy = objects::proxy_from_cloud(sensed.cloud);
  ProxyCheck check;
  check.errors = 2;
  const Rng errors(11);
  sim::TrialOptions lift = o.trial;
  lift.record_interval = 0.0;
  std::vector<int> score, planned;
  std::vector<std::vector<ProxyTrial>> table;  // every trial's outcome, for the margin's check below
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    Rng rng = errors.split(i);
    auto outcome = [&](const sim::TrialResult& r) { return ProxyTrial{r.success_lift, lift_margin(r, lift)}; };
    table.push_back({outcome(sim::run_trial(hand, proxy, grasps[i], lift))});
    planned.push_back(table.back().back().lift);
    int s = planned.back();
    for (int e = 0; e < check.errors; ++e) {
      table.back().push_back(outcome(sim::run_trial(
          hand, proxy, sim::with_wrist_error(grasps[i], sim::random_wrist_error(check.error_m, check.error_rad, rng)), lift)));
      s += table.back().back().lift;
    }
    score.push_back(s);
  }
  EXPECT_EQ(score[0], 0) << "the grasp in the air lifted the proxy";
  const int best = *std::max_element(score.begin(), score.end());
  ASSERT_GT(best, 0) << "no grasp of this fixture lifts the proxy: the choice is not exercised";
  const std::size_t expected = static_cast<std::size_t>(std::find(score.begin(), score.end(), best) - score.begin());
  int expected_tried = 0;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    expected_tried += 1 + check.errors;
    if (score[i] == 1 + check.errors) break;
  }
  const ProxyChoice c = choose_on_proxy(hand, proxy, grasps, grasps.size(), lift, check, errors);
  ASSERT_TRUE(c.index.has_value());
  EXPECT_EQ(*c.index, expected);
  EXPECT_EQ(c.score, best);
  EXPECT_LE(c.tried, expected_tried);  // fewer when a grasp's last trials cannot change the choice
  // k caps the grasps tried: the air grasp alone scores 0 → none
  const ProxyChoice none = choose_on_proxy(hand, proxy, grasps, 1, lift, check, errors);
  EXPECT_FALSE(none.index.has_value());
  EXPECT_EQ(none.score, 0);
  EXPECT_EQ(none.tried, 1 + check.errors);
  // no errors: the first grasp whose planned trial lifts it
  const auto first = std::find(planned.begin(), planned.end(), 1);
  const ProxyChoice plain = choose_on_proxy(hand, proxy, grasps, grasps.size(), lift, ProxyCheck{}, errors);
  ASSERT_EQ(plain.index.has_value(), first != planned.end());
  if (plain.index) {
    EXPECT_EQ(*plain.index, static_cast<std::size_t>(first - planned.begin()));
    EXPECT_EQ(plain.score, 1);
    EXPECT_EQ(plain.tried, static_cast<int>(*plain.index) + 1);
    EXPECT_NE(*plain.index, *c.index) << "the fixture's first lifting grasp is also its most robust: the score is not exercised";
  }
  // with a margin: the brute force on the measured outcomes (a margin just above the lowest
  // full-score grasp's worst, so that the search stops there, and one no grasp meets)
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& row : table) {
    double w = 0;
    for (const ProxyTrial& t : row) w = std::max(w, t.margin);
    lowest = std::min(lowest, w);
  }
  ASSERT_LT(lowest, 0.99) << "no grasp of this fixture lifts the proxy every time";
  for (double m : {std::min(1.0, lowest + 1e-6), std::max(lowest * 0.5, 1e-9)}) {
    ProxyCheck with_margin = check;
    with_margin.margin = m;
    const ProxyChoice got = choose_on_proxy(hand, proxy, grasps, grasps.size(), lift, with_margin, errors);
    const ProxyChoice want = brute_force_choice(table, m);
    ASSERT_EQ(got.index, want.index) << "margin " << m;
    EXPECT_EQ(got.score, want.score);
    EXPECT_LE(got.tried, want.tried);
    EXPECT_DOUBLE_EQ(got.margin, want.margin);
  }
  // with a light copy: each grasp's last trial, as planned, on the proxy of 0.3 of its mass and
  // inertia (the brute force on the measured outcomes, one more column)
  objects::Object light = proxy;
  light.mass_kg *= 0.3;
  light.inertia *= 0.3;
  std::vector<std::vector<ProxyTrial>> with_light = table;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const sim::TrialResult r = sim::run_trial(hand, light, grasps[i], lift);
    with_light[i].push_back(ProxyTrial{r.success_lift, lift_margin(r, lift)});
  }
  ProxyCheck light_check = check;
  light_check.light = 0.3;
  EXPECT_EQ(light_check.trials(), 2 + check.errors);
  const ProxyChoice got_light = choose_on_proxy(hand, proxy, grasps, grasps.size(), lift, light_check, errors);
  const ProxyChoice want_light = brute_force_choice(with_light, 0.0);
  ASSERT_EQ(got_light.index, want_light.index);
  EXPECT_EQ(got_light.score, want_light.score);
  EXPECT_LE(got_light.tried, want_light.tried);
  for (double m : {-0.1, 1.5, std::nan("")}) {
    ProxyCheck bad;
    bad.margin = m;
    EXPECT_THROW(bad.validate(), std::invalid_argument) << m;
    bad = ProxyCheck{};
    bad.light = m;
    EXPECT_THROW(bad.validate(), std::invalid_argument) << m;
  }
  for (auto bad : {ProxyCheck{-1}, ProxyCheck{1, std::nan(""), 0.01}, ProxyCheck{1, 0.003, -0.1}}) {
    EXPECT_THROW(bad.validate(), std::invalid_argument);
    EXPECT_THROW(choose_on_proxy(hand, proxy, grasps, 1, lift, bad, errors), std::invalid_argument);
  }
}

// The local refinement's plans: the plan itself, then moved by exactly +-d along each axis of
// its final wrist frame, every waypoint by the same vector, orientations and motor unchanged.
TEST(Refinement, VariantsMoveTheWholeTrajectoryAlongTheFinalWristAxes) {
  sim::Grasp g;
  g.type = "rim";
  const Eigen::Quaterniond q_end(Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()));
  for (int k = 0; k < 4; ++k) {
    const Eigen::Quaterniond qk = k == 3 ? q_end : Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * k, Eigen::Vector3d::UnitX()));
    g.wrist_trajectory.push_back({0.5 * k, Pose(Eigen::Vector3d(0.1 * k, -0.05, 0.4 - 0.03 * k), qk)});
    g.motor.push_back({0.5 * k, 0.25 * k});
  }
  const double d = 0.01;
  const std::vector<sim::Grasp> v = refinement_variants(g, d);
  ASSERT_EQ(v.size(), 7u);
  const Eigen::Matrix3d axes = q_end.toRotationMatrix();
  for (std::size_t i = 0; i < v.size(); ++i) {
    SCOPED_TRACE("variant " + std::to_string(i));
    const Eigen::Vector3d expected =
        i == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d((i % 2 == 1 ? d : -d) * axes.col(static_cast<int>((i - 1) / 2)));
    ASSERT_EQ(v[i].wrist_trajectory.size(), g.wrist_trajectory.size());
    for (std::size_t k = 0; k < g.wrist_trajectory.size(); ++k) {
      const Pose &a = v[i].wrist_trajectory[k].world_T_wrist, &b = g.wrist_trajectory[k].world_T_wrist;
      EXPECT_LT((a.position - b.position - expected).norm(), 1e-15);
      EXPECT_LT(a.rotation.angularDistance(b.rotation), 1e-12);
      EXPECT_EQ(v[i].wrist_trajectory[k].t, g.wrist_trajectory[k].t);
      EXPECT_EQ(v[i].motor[k].sigma, g.motor[k].sigma);
    }
  }
  // the moves are along the final frame's x, y, z in that order: orthogonal, +- pairs opposite
  const Eigen::Vector3d end = g.wrist_trajectory.back().world_T_wrist.position;
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR((v[1 + 2 * a].wrist_trajectory.back().world_T_wrist.position - end).dot(axes.col(a)), d, 1e-15);
  EXPECT_THROW(refinement_variants(g, -0.01), std::invalid_argument);
  EXPECT_THROW(refinement_variants(g, std::nan("")), std::invalid_argument);
}

// The refinement's turns (refine_turn_rad): after the seven plans above, six more, the whole
// trajectory turned by exactly +-a about the x, y, z axes of the final wrist frame, about the
// final wrist position: each waypoint p -> p_e + R (p - p_e), q -> R q with R = AngleAxis(+-a,
// axis), checked against that formula built here; the first seven are refinement_variants
// without turns to the bit, the motor and times unchanged.
TEST(Refinement, TurnsTurnTheWholeTrajectoryAboutTheFinalWristPosition) {
  sim::Grasp g;
  g.type = "pinch";
  const Eigen::Quaterniond q_end(Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, 1, -0.7).normalized()));
  for (int k = 0; k < 5; ++k) {
    const Eigen::Quaterniond qk = k == 4 ? q_end : Eigen::Quaterniond(Eigen::AngleAxisd(0.15 * k, Eigen::Vector3d::UnitY()));
    g.wrist_trajectory.push_back({0.4 * k, Pose(Eigen::Vector3d(0.2 - 0.04 * k, 0.03 * k, 0.35 - 0.05 * k), qk)});
    g.motor.push_back({0.4 * k, 0.2 * k});
  }
  const double d = 0.01, a = 5.0 * EIGEN_PI / 180.0;
  const std::vector<sim::Grasp> moves = refinement_variants(g, d);
  const std::vector<sim::Grasp> v = refinement_variants(g, d, a);
  ASSERT_EQ(v.size(), 13u);
  for (std::size_t i = 0; i < moves.size(); ++i)
    for (std::size_t k = 0; k < g.wrist_trajectory.size(); ++k) {
      EXPECT_EQ(v[i].wrist_trajectory[k].world_T_wrist.position, moves[i].wrist_trajectory[k].world_T_wrist.position);
      EXPECT_EQ(v[i].wrist_trajectory[k].world_T_wrist.rotation.coeffs(), moves[i].wrist_trajectory[k].world_T_wrist.rotation.coeffs());
    }
  const Eigen::Matrix3d axes = q_end.toRotationMatrix();
  const Eigen::Vector3d p_e = g.wrist_trajectory.back().world_T_wrist.position;
  for (std::size_t i = 7; i < v.size(); ++i) {
    SCOPED_TRACE("variant " + std::to_string(i) + " (" + refinement_variant_name(static_cast<int>(i)) + ")");
    const int axis = static_cast<int>(i - 7) / 2;
    const double angle = (i - 7) % 2 == 0 ? a : -a;
    const Eigen::Quaterniond r(Eigen::AngleAxisd(angle, axes.col(axis)));
    ASSERT_EQ(v[i].wrist_trajectory.size(), g.wrist_trajectory.size());
    for (std::size_t k = 0; k < g.wrist_trajectory.size(); ++k) {
      const Pose &t = v[i].wrist_trajectory[k].world_T_wrist, &o = g.wrist_trajectory[k].world_T_wrist;
      EXPECT_LT((t.position - (p_e + r * (o.position - p_e))).norm(), 1e-14);
      EXPECT_LT(t.rotation.angularDistance(r * o.rotation), 1e-12);
      EXPECT_EQ(v[i].wrist_trajectory[k].t, g.wrist_trajectory[k].t);
      EXPECT_EQ(v[i].motor[k].sigma, g.motor[k].sigma);
    }
    // the final pose keeps its position and turns by exactly a about its own axis
    EXPECT_LT((v[i].wrist_trajectory.back().world_T_wrist.position - p_e).norm(), 1e-15);
    EXPECT_NEAR(v[i].wrist_trajectory.back().world_T_wrist.rotation.angularDistance(q_end), a, 1e-12);
  }
  EXPECT_STREQ(refinement_variant_name(0), "the plan itself");
  EXPECT_STREQ(refinement_variant_name(6), "-z");
  EXPECT_STREQ(refinement_variant_name(7), "+rx");
  EXPECT_STREQ(refinement_variant_name(kMaxRefinementVariant), "-rz");
  EXPECT_THROW(refinement_variant_name(kMaxRefinementVariant + 1), std::invalid_argument);
  EXPECT_THROW(refinement_variant_name(-1), std::invalid_argument);
  EXPECT_EQ(refinement_variants(g, d, 0.0).size(), 7u);
  EXPECT_THROW(refinement_variants(g, d, -0.1), std::invalid_argument);
  EXPECT_THROW(refinement_variants(g, d, static_cast<double>(EIGEN_PI)), std::invalid_argument);
  EXPECT_THROW(refinement_variants(g, d, std::nan("")), std::invalid_argument);
  EvaluationOptions o;
  o.refine_offset_m = 0.01;
  o.refine_turn_rad = a;
  EXPECT_NO_THROW(o.validate());
  o.refine_turn_rad = std::numeric_limits<double>::infinity();
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.refine_turn_rad = a;
  o.refine_offset_m = 0.0;  // turns without the moves: refused
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

// The local refinement (refine_offset_m) executes the first of the seven variants that lifts
// the proxy (no errors: the choice is choose_on_proxy's first-lift), else the plan itself.
// Checked against the same trials without it (same inference) and against each variant run
// here on the proxy rebuilt from the trial's cloud; the refined plan is the one kept by
// plans_out, and its replay reproduces the trial.
TEST(Evaluate, RefinementExecutesTheFirstVariantThatLiftsTheProxy) {
  const hand::HandModel hand = hand::HandModel::softhand();
  EvaluationOptions o = small_inference_options(3);
  o.infer.top = 4;
  const learn::GraspModels models = learn::learn_models(std::string(BASIN_DATA_DIR) + "/demos", hand);
  const std::vector<objects::Object> objs = {objects::make_object("tumbler")};
  std::vector<TrialDetail> plain_detail, refined_detail;
  const std::vector<TrialRecord> plain =
      evaluate(models, hand, objs, o, {}, [&](const TrialRecord&, const TrialDetail& d) { plain_detail.push_back(d); });
  o.refine_offset_m = 0.01;
  o.refine.errors = 0;
  const std::string kept = ::testing::TempDir() + "basin_refine_plans";
  std::filesystem::remove_all(kept);
  std::filesystem::create_directories(kept);
  o.plans_out = kept;
  const std::vector<TrialRecord> refined =
      evaluate(models, hand, objs, o, {}, [&](const TrialRecord&, const TrialDetail& d) { refined_detail.push_back(d); });
  ASSERT_EQ(refined.size(), 3u);
  sim::TrialOptions lift = o.trial;
  lift.record_interval = 0.0;
  int moved = 0;
  for (std::size_t i = 0; i < refined.size(); ++i) {
    const TrialRecord &p = plain[i], &r = refined[i];
    SCOPED_TRACE(r.object + " placement " + std::to_string(r.placement));
    ASSERT_FALSE(r.grasp_type.empty());
    EXPECT_EQ(r.likelihood, p.likelihood);  // the same grasp, refined
    EXPECT_EQ(p.refined, 0);
    EXPECT_EQ(p.refine_tried, 0);
    const objects::Object proxy = objects::proxy_from_cloud(refined_detail[i].cloud);
    // the plan as plans_out keeps it (quaternions renormalised by the JSON round trip), as the run refines it
    sim::GraspPlan one;
    one.grasps.push_back(plain_detail[i].grasp);
    const sim::Grasp as_kept = sim::parse_grasp_plan(sim::grasp_plan_to_json(one), "plan").grasps.front();
    const std::vector<sim::Grasp> variants = refinement_variants(as_kept, o.refine_offset_m);
    int first = -1, tried = 0;
    for (std::size_t k = 0; k < variants.size() && first < 0; ++k) {
      ++tried;
      if (sim::run_trial(hand, proxy, variants[k], lift).success_lift) first = static_cast<int>(k);
    }
    EXPECT_EQ(r.refined, std::max(first, 0));
    EXPECT_EQ(r.refine_tried, tried);
    // the executed plan is that variant: the final wrist moved by the variant's vector
    const Eigen::Vector3d executed = refined_detail[i].grasp.wrist_trajectory.back().world_T_wrist.position;
    EXPECT_LT((executed - variants[static_cast<std::size_t>(r.refined)].wrist_trajectory.back().world_T_wrist.position).norm(),
              1e-12);
    EXPECT_LT((refined_detail[i].world_T_wrist.position - plain_detail[i].world_T_wrist.position -
               (executed - plain_detail[i].grasp.wrist_trajectory.back().world_T_wrist.position)).norm(),
              1e-12);  // the predicted equilibrium moved with it
    if (r.refined == 0) {
      EXPECT_EQ(r.success_lift, p.success_lift);
    } else {
      ++moved;
    }
  }
  EXPECT_GE(moved, 1) << "no trial of this fixture refined its plan: the choice is not exercised";
  // the kept plans are the refined ones: a replay executes them to the same verdicts
  EvaluationOptions replay = o;
  replay.plans_out.clear();
  replay.replay_plans = kept;
  const std::vector<TrialRecord> again = evaluate(models, hand, objs, replay);
  ASSERT_EQ(again.size(), refined.size());
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].refined, refined[i].refined);
    EXPECT_EQ(again[i].refine_tried, refined[i].refine_tried);
    EXPECT_EQ(again[i].success_lift, refined[i].success_lift);
    EXPECT_EQ(again[i].displacement_m, refined[i].displacement_m);
  }
  std::filesystem::remove_all(kept);
  EvaluationOptions bad = o;
  bad.refine_offset_m = -1.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.refine_offset_m = 0.01;
  bad.planner = Planner::kRandom;
  bad.plans_out.clear();
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// verify_per_type: the verification's (and the audit's) candidates are the best N of each
// grasp type in rank order. Against the same trials without it (inference unchanged, so the
// ranking's head is the same): the first candidate is the best grasp, the ranks rise, no type
// comes more than N times, each candidate is the best of its type that the plain top 10 shows
// (where it shows one), and the executed grasp is the first candidate that lifts the proxy.
TEST(Evaluate, VerificationPerTypeTriesTheBestOfEachType) {
  const hand::HandModel hand = hand::HandModel::softhand();
  EvaluationOptions o = small_inference_options(1);
  o.infer.top = 10;
  const learn::GraspModels models = learn::learn_models(std::string(BASIN_DATA_DIR) + "/demos", hand);
  const std::vector<objects::Object> objs = {objects::make_object("tumbler")};
  o.audit_top = 10;
  const std::vector<TrialRecord> plain = evaluate(models, hand, objs, o);
  o.verify_top = 6;
  o.audit_top = 6;
  o.verify_per_type = 1;
  const std::vector<TrialRecord> per_type = evaluate(models, hand, objs, o);
  ASSERT_EQ(per_type.size(), plain.size());
  for (std::size_t i = 0; i < per_type.size(); ++i) {
    const TrialRecord &p = plain[i], &v = per_type[i];
    SCOPED_TRACE(v.object + " placement " + std::to_string(v.placement));
    ASSERT_FALSE(v.candidates.empty());
    EXPECT_GE(v.grasps, p.grasps);  // every ranked grasp kept
    EXPECT_EQ(v.candidates.front().rank, 0);
    EXPECT_EQ(v.candidates.front().likelihood, p.candidates.front().likelihood);
    std::map<std::string, int> seen;
    int first_lift = -1;
    for (std::size_t r = 0; r < v.candidates.size(); ++r) {
      const CandidateRecord& c = v.candidates[r];
      if (r > 0) {
        EXPECT_GT(c.rank, v.candidates[r - 1].rank);
      }
      EXPECT_EQ(++seen[c.grasp_type], 1) << c.grasp_type << " twice";
      // the plain run's top 10: the first of this type there is this one, if it is there at all
      for (const CandidateRecord& q : p.candidates)
        if (q.grasp_type == c.grasp_type) {
          EXPECT_EQ(q.rank, c.rank);
          EXPECT_EQ(q.likelihood, c.likelihood);
          break;
        }
      if (c.proxy.lift && first_lift < 0) first_lift = c.rank;
    }
    EXPECT_EQ(seen.size(), models.types.size()) << "not one candidate of every type";
    EXPECT_EQ(v.rank, first_lift < 0 ? 0 : first_lift);
    const auto executed = std::find_if(v.candidates.begin(), v.candidates.end(),
                                       [&](const CandidateRecord& c) { return c.rank == v.rank; });
    ASSERT_NE(executed, v.candidates.end());
    EXPECT_EQ(executed->object.lift, v.success_lift);
  }
  o.verify_per_type = -1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

// Placements run concurrently (EvaluationOptions::jobs) give the same records, in the same
// order, as one at a time; only the wall times differ. The observer is called in order from
// the calling thread, and an observer's exception stops the run and comes out of evaluate.
TEST(Evaluate, ConcurrentPlacementsGiveTheSameRecordsInOrder) {
  const hand::HandModel hand = hand::HandModel::softhand();
  EvaluationOptions o = random_lift_options(3);
  const std::vector<objects::Object> objs = {objects::make_object("coffee_tin"), objects::make_object("cup")};
  auto without_times = [](std::vector<TrialRecord> records) {
    for (TrialRecord& r : records) r.infer_s = r.trial_s = r.verify_s = 0.0;
    return records_csv(records);
  };
  const std::vector<TrialRecord> serial = evaluate(learn::GraspModels{}, hand, objs, o);
  ASSERT_EQ(serial.size(), 4u);
  o.jobs = 3;
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<std::string> order;
  const std::vector<TrialRecord> concurrent =
      evaluate(learn::GraspModels{}, hand, objs, o, {}, [&](const TrialRecord& r, const TrialDetail&) {
        EXPECT_EQ(std::this_thread::get_id(), caller);
        order.push_back(r.object + "/" + std::to_string(r.placement));
      });
  EXPECT_EQ(without_times(concurrent), without_times(serial));
  EXPECT_EQ(order, (std::vector<std::string>{"coffee_tin/0", "coffee_tin/1", "cup/0", "cup/1"}));

  // ... and so do inferred grasps (inference's own threads inside each job).
  EvaluationOptions small = small_inference_options(2);
  const learn::GraspModels models = learn::learn_models(std::string(BASIN_DATA_DIR) + "/demos", hand);
  const std::vector<objects::Object> mug = {objects::make_object("mug_round")};
  const std::vector<TrialRecord> inferred = evaluate(models, hand, mug, small);
  small.jobs = 2;
  EXPECT_EQ(without_times(evaluate(models, hand, mug, small)), without_times(inferred));
  ASSERT_EQ(inferred.size(), 2u);
  EXPECT_FALSE(inferred[0].grasp_type.empty());

  o.jobs = 2;
  int calls = 0;
  EXPECT_THROW(evaluate(learn::GraspModels{}, hand, objs, o, {},
                        [&](const TrialRecord&, const TrialDetail&) {
                          if (++calls == 2) throw std::runtime_error("observer failed");
                        }),
               std::runtime_error);
  EXPECT_EQ(calls, 2);
  o.jobs = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace basin::eval

namespace basin::eval {
namespace {

// A plan record survives its JSON bit for bit (the replay executes exactly the kept plan),
// a record without a plan keeps its reason, and bad content names the file.
TEST(PlanRecord, RoundTripsExactlyAndRefusesBadContent) {
  PlanRecord r;
  r.object = "jug";
  r.placement = 3;
  r.seed = 7;
  r.planner = "inference";
  r.grasps = 10;
  r.grasp_type = "handle";
  r.example = 2;
  r.likelihood = 115.58812345678901;
  r.predicted_world_T_wrist = Pose(Eigen::Vector3d(0.1, -0.2, 0.3),
                                   Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())));
  r.predicted_configuration = Eigen::VectorXd::LinSpaced(19, 0.0, 1.0 / 3.0);
  sim::Grasp g;
  g.type = "handle";
  for (int k = 0; k < 5; ++k) {
    const double t = 0.1 * k + 1e-3 / 3.0;
    g.wrist_trajectory.push_back({t, Pose(Eigen::Vector3d(0.01 * k, 0.02, 0.3 - 0.001 * k / 3.0),
                                          Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k + 0.05, Eigen::Vector3d::UnitZ())))});
    g.motor.push_back({t, 0.2 * k / 3.0});
  }
  r.grasp = g;
  r.rank = 2;
  r.proxy_tried = 3;
  r.proxy_lifted = 1;
  // The first read renormalises the quaternions (a last-bit change); from then on the record
  // is a fixed point, which is what run_placement executes when it keeps plans.
  const PlanRecord once = parse_plan_record(plan_record_json(r), "p.json");
  const std::string text = plan_record_json(once);
  const PlanRecord back = parse_plan_record(text, "p.json");
  EXPECT_EQ(plan_record_json(back), text);
  g = *once.grasp;
  EXPECT_EQ(back.likelihood, r.likelihood);
  EXPECT_EQ(back.predicted_configuration, r.predicted_configuration);
  EXPECT_EQ(back.rank, 2);
  EXPECT_EQ(back.proxy_tried, 3);
  EXPECT_EQ(back.proxy_lifted, 1);
  EXPECT_EQ(back.refined, 0);
  {  // the local refinement's fields round trip; absent (older records): 0, 0; a variant past 6 is refused
    PlanRecord refined = once;
    refined.refined = 4;
    refined.refine_tried = 11;
    const PlanRecord rb = parse_plan_record(plan_record_json(refined), "r.json");
    EXPECT_EQ(rb.refined, 4);
    EXPECT_EQ(rb.refine_tried, 11);
    nlohmann::json j = nlohmann::json::parse(plan_record_json(refined));
    j.erase("refinement");
    EXPECT_EQ(parse_plan_record(j.dump(), "r.json").refined, 0);
    j["refinement"] = {{"refined", 12}, {"refine_tried", 30}};  // the last turn (refine_turn_rad)
    EXPECT_EQ(parse_plan_record(j.dump(), "r.json").refined, 12);
    j["refinement"] = {{"refined", 13}, {"refine_tried", 39}};
    EXPECT_THROW(parse_plan_record(j.dump(), "r.json"), std::invalid_argument);
    j["refinement"] = {{"refined", -1}, {"refine_tried", 3}};
    EXPECT_THROW(parse_plan_record(j.dump(), "r.json"), std::invalid_argument);
  }
  // A record kept before the verification existed has none (0, 0, 0); a rank outside the
  // grasps tried is refused, naming the file.
  nlohmann::json old_record = nlohmann::json::parse(text);
  old_record.erase("verification");
  const PlanRecord old_back = parse_plan_record(old_record.dump(), "old.json");
  EXPECT_EQ(old_back.rank, 0);
  EXPECT_EQ(old_back.proxy_tried, 0);
  nlohmann::json bad_rank = nlohmann::json::parse(text);
  bad_rank["verification"]["rank"] = 3;
  try {
    parse_plan_record(bad_rank.dump(), "bad.json");
    FAIL() << "a rank beyond the grasps tried was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
  ASSERT_TRUE(back.grasp.has_value());
  ASSERT_EQ(back.grasp->wrist_trajectory.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(back.grasp->wrist_trajectory[k].t, g.wrist_trajectory[k].t);
    EXPECT_EQ(back.grasp->wrist_trajectory[k].world_T_wrist.position, g.wrist_trajectory[k].world_T_wrist.position);
    EXPECT_EQ(back.grasp->wrist_trajectory[k].world_T_wrist.rotation.coeffs(),
              g.wrist_trajectory[k].world_T_wrist.rotation.coeffs());
    EXPECT_EQ(back.grasp->motor[k].sigma, g.motor[k].sigma);
  }

  PlanRecord none;
  none.object = "plate";
  none.planner = "inference";
  none.reason = "no reachable grasp found";
  const PlanRecord none_back = parse_plan_record(plan_record_json(none), "n.json");
  EXPECT_FALSE(none_back.grasp.has_value());
  EXPECT_EQ(none_back.reason, "no reachable grasp found");

  auto refused = [](const std::string& text, const std::string& needle) {
    try {
      parse_plan_record(text, "bad.json");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused("", "not JSON");
  refused("[1, 2]", "not a plan record");
  refused("{\"format_version\": 2}", "format_version 2");
  refused("{\"format_version\": 1, \"object\": \"jug\"}", "not a plan record");
  const std::string key = "\"world_T_wrist\": [";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  std::string huge = text, short_pose = text;
  huge.replace(at, key.size(), key + "1e999, ");  // 8 values, the first one overflowing
  refused(huge, "1e999");
  short_pose.replace(at, key.size() + text.substr(at + key.size()).find(',') + 1, key);  // the first value dropped
  refused(short_pose, "6 values, not 7");
}

}  // namespace
}  // namespace basin::eval

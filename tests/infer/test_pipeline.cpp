// The inference pipeline: trajectory selection (analytic multinomial), seeds (the seed link
// lands on its sample), reachability, annealing to a known optimum, the whole pipeline on a
// flat patch whose optimum is known, determinism and a valid grasp plan on the SoftHand, and
// clear errors for bad inputs. The shipped-models test skips until data/demos exists.
#include <limits>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <vector>

#include "basin/cloud/sensor.hpp"
#include "basin/core/io.hpp"
#include "basin/formats/grasp_plan.hpp"
#include "basin/hand/geometry.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/hand/synergy.hpp"
#include "basin/infer/candidates.hpp"
#include "basin/infer/pipeline.hpp"
#include "basin/learn/learner.hpp"
#include "basin/objects/object.hpp"
#include "basin/optimizers/annealing.hpp"
#include "synthetic_models.hpp"
#include "tiny_hand.hpp"
#include "tip_models.hpp"

namespace basin::infer {
namespace {

using testing::flat_cloud;
using testing::kDown;
using testing::straight_reach;
using testing::tiny_models;
using testing::tiny_wrist_T_tip;





TEST(TrajectorySelection, GaussianWeightedMultinomialOnTheFinalConfiguration) {
  learn::TypeModel type;
  type.name = "t";
  for (int e = 0; e < 2; ++e) {
    learn::ExampleModel ex;
    ex.trajectories = {straight_reach(3, 0.1 + 0.2 * e), straight_reach(3, 0.2 + 0.2 * e)};
    type.examples.push_back(ex);
  }
  const std::vector<TrajectoryRef> refs = type_trajectories(type);
  ASSERT_EQ(refs.size(), 4u);
  EXPECT_EQ(refs[2].example, 1);
  EXPECT_EQ(refs[3].trajectory, 1);
  const double h = 0.25, sigma = 0.1;
  const std::vector<double> p = trajectory_probabilities(type, Eigen::VectorXd::Constant(1, h), sigma);
  const double finals[4] = {0.1, 0.2, 0.3, 0.4};
  double z = 0;
  for (double f : finals) z += std::exp(-(f - h) * (f - h) / (2 * sigma * sigma));
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(p[j], std::exp(-(finals[j] - h) * (finals[j] - h) / (2 * sigma * sigma)) / z, 1e-12);
  // Far from every trajectory the weights stay finite and normalised (log domain).
  const std::vector<double> far = trajectory_probabilities(type, Eigen::VectorXd::Constant(1, 50.0), sigma);
  EXPECT_NEAR(far[3], 1.0, 1e-12);
  EXPECT_THROW(trajectory_probabilities(type, Eigen::VectorXd::Constant(1, 0.0), 0.0), std::invalid_argument);
}

TEST(Seeds, TheSeedLinkLandsOnItsSampleWithAClampedConfiguration) {
  const hand::HandModel hand = testing::tiny_hand();
  const learn::GraspModels models = tiny_models(hand);
  const cloud::ObjectModel object = cloud::make_object_model(flat_cloud(0.05), {});
  QueryOptions qo;
  qo.kernels = 500;
  const QueryDensitySet q = make_query_densities(models, object, qo, 3);
  const density::VectorDensity c = models.types[0].configuration_model();
  const std::vector<Seed> seeds = make_seeds(hand, models.types[0], q[0], c, 50, 0.0, Rng(9));
  ASSERT_EQ(seeds.size(), 50u);
  for (const Seed& s : seeds) {
    EXPECT_EQ(s.example, 0);
    EXPECT_EQ(s.contact, 0);
    ASSERT_EQ(s.configuration.size(), 1);
    EXPECT_GE(s.configuration[0], -1.0);
    EXPECT_LE(s.configuration[0], 1.0);
    const Pose tip = s.world_T_wrist * tiny_wrist_T_tip(s.configuration[0]);  // FK by hand
    EXPECT_LT((tip.position - s.world_T_link.position).norm(), 1e-12);
    EXPECT_LT(rotation_angle(tip.rotation, s.world_T_link.rotation), 1e-9);
  }
  // Seed n depends on n only.
  const std::vector<Seed> again = make_seeds(hand, models.types[0], q[0], c, 60, 0.0, Rng(9));
  EXPECT_EQ(again[17].world_T_wrist.position, seeds[17].world_T_wrist.position);
  // No example with query densities: a clear error.
  const std::vector<std::vector<QueryDensity>> empty(1);
  EXPECT_THROW(make_seeds(hand, models.types[0], empty, c, 5, 0.0, Rng(1)), std::invalid_argument);
}

TEST(Reachability, TheHandBelowTheTableOrOutsideTheWorkspaceIsUnreachable) {
  const hand::HandModel hand = testing::tiny_hand();
  WarpedTrajectory w;
  for (int k = 0; k < 3; ++k) {
    w.t.push_back(k);
    w.world_T_wrist.push_back(Pose(Eigen::Vector3d(0, 0, 0.2 - 0.05 * k), kDown));  // tip pointing down
    w.configuration.push_back(Eigen::VectorXd::Zero(1));
    w.motor.push_back(0);
  }
  // Lowest point at the last waypoint: 0.1 − 0.05 − 0.015 = 0.035 m above the table.
  ReachabilityOptions o;
  std::string why;
  EXPECT_TRUE(reachable(hand, w, o, Eigen::Vector3d::Zero(), &why));
  o.table_z = 0.04;  // a table 4 cm up: the hand reaches 5 mm below it, beyond a 4 mm margin
  o.table_margin = 0.004;
  EXPECT_FALSE(reachable(hand, w, o, Eigen::Vector3d::Zero(), &why));
  EXPECT_NE(why.find("below the table"), std::string::npos) << why;
  o.table_margin = 0.006;
  EXPECT_TRUE(reachable(hand, w, o, Eigen::Vector3d::Zero()));
  o = {};
  o.workspace_radius = 0.15;
  EXPECT_FALSE(reachable(hand, w, o, Eigen::Vector3d::Zero(), &why));
  EXPECT_NE(why.find("workspace"), std::string::npos) << why;
  o.enabled = false;
  EXPECT_TRUE(reachable(hand, w, o, Eigen::Vector3d::Zero()));
}

TEST(Reachability, APlanThatStartsWithTheCloudInsideTheOpenHandIsUnreachable) {
  // The tip box (half extents 10, 8, 15 mm) of the open hand (σ = 0) at each waypoint, its
  // centre written out by hand: wrist · (0, 0, 0.05) · Rot(x, q0). Oracles: a point at the
  // start's tip centre is 8 mm deep (the smallest half extent), one 14.5 mm along the tip's
  // own z axis is 0.5 mm deep; a point inside the hand at a LATER waypoint only is allowed.
  const hand::HandModel hand = testing::tiny_hand();
  const double q0 = hand::free_space_closing(hand, 0.0)[0];
  WarpedTrajectory w;
  for (int k = 0; k < 3; ++k) {
    w.t.push_back(k);
    w.world_T_wrist.push_back(Pose(Eigen::Vector3d(0, 0, 0.3 - 0.05 * k), kDown));
    w.configuration.push_back(Eigen::VectorXd::Constant(1, 0.5));  // not what the start poses
    w.motor.push_back(0.5 * k);
  }
  auto tip_at = [&](int k) { return w.world_T_wrist[k] * tiny_wrist_T_tip(q0); };
  auto grid_of = [](const Eigen::Vector3d& p) { return hand::PointGrid(std::vector<Eigen::Vector3d>{p}); };
  ReachabilityOptions o;
  std::string why;
  const Eigen::Vector3d centre(0, 0, 0.1);
  const hand::PointGrid deep = grid_of(tip_at(0).position);
  EXPECT_FALSE(reachable(hand, w, o, centre, &why, &deep));
  EXPECT_NE(why.find("starts in collision"), std::string::npos) << why;
  EXPECT_NE(why.find("8.0 mm inside tip"), std::string::npos) << why;
  EXPECT_TRUE(reachable(hand, w, o, centre, nullptr, nullptr)) << "no cloud: not checked";
  const hand::PointGrid shallow = grid_of(tip_at(0) * Eigen::Vector3d(0, 0, 0.0145));
  EXPECT_TRUE(reachable(hand, w, o, centre, &why, &shallow)) << "0.5 mm is within the 1 mm tolerance";
  o.start_penetration = 0.0004;
  EXPECT_FALSE(reachable(hand, w, o, centre, &why, &shallow));
  o.start_penetration = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(reachable(hand, w, o, centre, &why, &deep)) << "infinite tolerance: not checked";
  o = {};
  const hand::PointGrid later = grid_of(tip_at(2).position);
  EXPECT_GT(tip_at(0).position.z() - tip_at(2).position.z(), 0.09);
  EXPECT_TRUE(reachable(hand, w, o, centre, &why, &later)) << "only the start is checked";
  o.enabled = false;
  EXPECT_TRUE(reachable(hand, w, o, centre, &why, &deep));
  o = {};
  o.start_penetration = -0.001;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.start_penetration = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(Annealing, FindsTheKnownOptimumOfASingleKernelModel) {
  // Q: one kernel at s*; C: one kernel at q* = 0.3. The optimum of Eq. 21 puts the tip at s*
  // with q = q*: wrist* = s* · wrist_T_tip(q*)⁻¹.
  const hand::HandModel hand = testing::tiny_hand();
  const Pose s_star(Eigen::Vector3d(0.02, -0.01, 0.12), Eigen::Quaterniond(Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, 1, 0).normalized())));
  QueryOptions qo;
  const std::vector<QueryDensity> queries = {QueryDensity({s_star}, {1.0}, 0.005, 200, hand.link_index("tip"), "tip", qo)};
  const density::VectorDensity c({Eigen::VectorXd::Constant(1, 0.3)}, {1.0}, 0.1);
  const learn::ReachTrajectory tr = straight_reach(5, 0.3);
  const LikelihoodContext context{&hand, &c, &queries, nullptr, 1.0};
  const Pose wrist_star = s_star * tiny_wrist_T_tip(0.3).inverse();
  Rng rng(4);
  std::vector<GraspProblem> problems;
  std::vector<Eigen::VectorXd> starts;
  for (int i = 0; i < 200; ++i) {
    const Pose reference = wrist_star * Pose(0.02 * rng.normal_vector<3>(), quaternion_exp<double>(0.2 * rng.normal_vector<3>()));
    problems.emplace_back(GraspLikelihood(context, tr, reference));
    starts.push_back(problems.back().likelihood().start(Eigen::VectorXd::Constant(1, rng.uniform(-0.5, 0.9))));
  }
  std::vector<const opt::Problem*> ptr;
  for (const GraspProblem& p : problems) ptr.push_back(&p);
  opt::AnnealingOptions ao;
  ao.steps = 300;
  ao.step_scale = (Eigen::VectorXd(7) << 0.003, 0.003, 0.003, 0.0447, 0.0447, 0.0447, 0.05).finished();
  const opt::PopulationResult r = opt::anneal(ptr, starts, ao);
  const GraspLikelihood& best = problems[r.best_origin].likelihood();
  const Pose wrist = best.world_T_wrist(r.summary.x);
  // Precision: the proposals shrink with T (σ = T·s), so late chains barely move and the
  // best point is found while T is still high: the test asks for the optimum within about
  // a kernel's σ_p in position and 0.15 rad in angle (Θ's cost κθ²/8 = 0.56 nats there),
  // and far better than every start.
  const Pose tip = wrist * tiny_wrist_T_tip(r.summary.x[6]);
  EXPECT_LT((tip.position - s_star.position).norm(), 0.004);
  EXPECT_LT(rotation_angle(tip.rotation, s_star.rotation), 0.15);
  EXPECT_LT((wrist.position - wrist_star.position).norm(), 0.01);
  EXPECT_NEAR(r.summary.x[6], 0.3, 0.06);
  EXPECT_LT(r.summary.final_cost, r.summary.initial_cost - 4.0) << "better than the best start";
  // The optimum's cost, written out: −log N1(0|0.1) − log(N3(0|5 mm) Θ(μ|μ, 200)).
  const double optimum = -(-0.5 * std::log(2 * M_PI * 0.01)) -
                         (-1.5 * std::log(2 * M_PI * 25e-6) +
                          testing::brute_log_theta(Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), 200));
  EXPECT_GE(r.summary.final_cost, optimum - 1e-9);
  EXPECT_LT(r.summary.final_cost, optimum + 1.0);
}

InferOptions small_options() {
  InferOptions o;
  o.query.kernels = 800;
  o.seeds = 200;
  o.steps = 80;
  o.top = 5;
  return o;
}

/// The workload of the flat-patch tests: 300 seeds, 200 steps, query densities cut off at
/// 5 σ_p (the default, set here so that the tolerances below stay tied to it). The fixture is
/// sparse (K_Q = 800 on 10 × 10 cm at σ_p = 5 mm); at a 3 σ_p cut-off (~50 kernels in the ball)
/// the final tip's tilt is larger (median 10.6° against 7.9° over seeds 1–12).
InferOptions flat_patch_options() {
  InferOptions o = small_options();
  o.steps = 200;
  o.seeds = 300;
  o.query.cutoff_sigmas = 5.0;
  return o;
}

/// The inference seeds the flat-patch tests run. One search lands wherever the sparse query
/// density's bumps put it: over seeds 1–24 (K_Q = 800) the final tip's height
/// error has a median of 1.9 mm but reaches 12 mm, its tilt a median of 0.16 rad but reaches
/// 0.33, and four of 24 touch the patch; 800 annealing steps instead of 200 do not narrow
/// this. So the tests assert medians over nine seeds (a property of the search, not of one
/// draw) and wide bounds on every run.
constexpr int kFlatPatchRuns = 9;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

TEST(Infer, FlatPatchGraspPutsTheTipAtTheLearnedOffset) {
  // The whole pipeline on a cloud whose answer is known: a flat patch at z = 5 cm and a
  // contact model holding the tip 2 cm above flat features, facing down, configuration 0.3.
  const hand::HandModel hand = testing::tiny_hand();
  const learn::GraspModels models = tiny_models(hand);
  // A smoother density than the shared workload's (K_Q = 4000): over eight windows of nine
  // seeds (1–72) the medians below stayed at ≤ 3.5 mm, ≤ 0.17 rad and ≤ 0.045; at K_Q = 800
  // one window's height median was 5.3 mm.
  InferOptions o = flat_patch_options();
  o.query.kernels = 4000;
  std::vector<double> dz, tilt, dq, collision;
  for (int seed = 1; seed <= kFlatPatchRuns; ++seed) {
    SCOPED_TRACE("inference seed " + std::to_string(seed));
    Rng rng(seed);
    const InferResult r = infer(models, flat_cloud(0.05), hand, o, rng);
    ASSERT_FALSE(r.grasps.empty());
    EXPECT_EQ(r.n_q_max, 1);
    const RankedGrasp& g = r.grasps.front();
    const Pose tip = g.world_T_wrist * tiny_wrist_T_tip(g.configuration[0]);
    dz.push_back(std::abs(tip.position.z() - 0.07));
    tilt.push_back(std::acos(std::clamp((tip.rotation * Eigen::Vector3d::UnitZ()).dot(-Eigen::Vector3d::UnitZ()), -1.0, 1.0)));
    dq.push_back(std::abs(g.configuration[0] - 0.3));
    collision.push_back(g.terms.collision);
    // Every run: over the patch (±5 cm, plus 2 σ_p: the kernels of edge features reach past
    // it), above it, facing down within 30°, q near the example's.
    EXPECT_LT(std::abs(tip.position.x()), 0.06);
    EXPECT_LT(std::abs(tip.position.y()), 0.06);
    EXPECT_LT(dz.back(), 0.02) << "the tip's height " << tip.position.z();
    EXPECT_LT(tilt.back(), 0.5);
    EXPECT_LT(dq.back(), 0.15);
    for (std::size_t i = 1; i < r.grasps.size(); ++i) EXPECT_LE(r.grasps[i - 1].cost, r.grasps[i].cost);
    EXPECT_NEAR(g.cost, g.terms.normalised(), 1e-12);
  }
  // The search's typical answer: the tip within σ_p = 5 mm of the learned 2 cm offset, facing
  // down, q within C^g's σ = 0.1 of the example's 0.3 (most within 0.07), and clear of the
  // patch (the tip's face stays 5 mm above it at the offset).
  EXPECT_LT(median(dz), 0.005);
  EXPECT_LT(median(tilt), 0.25);
  EXPECT_LT(median(dq), 0.07);
  EXPECT_EQ(median(collision), 0.0);
}

TEST(Infer, CollisionCloudReplacesTheSensedCloudInW) {
  // W scores penetration against InferOptions::collision_cloud when it is given. Oracles:
  // the sensed cloud itself as the collision cloud changes nothing, bit for bit; a plane of
  // points through the tip's learned place (2 cm above the patch), which the plain grasp
  // penetrates, makes the search keep the tip out of it.
  const hand::HandModel hand = testing::tiny_hand();
  const learn::GraspModels models = tiny_models(hand);
  InferOptions o = flat_patch_options();
  const cloud::PointCloud patch = flat_cloud(0.05);
  const cloud::PointCloud plane = flat_cloud(0.07);
  hand::HandData data(hand);
  auto through_plane = [&](const RankedGrasp& g) {
    hand::forward_kinematics(hand, data, g.world_T_wrist, g.configuration);
    return hand::max_penetration(hand, data, plane.points).depth;
  };
  {
    Rng a(5), b(5);
    const InferResult plain = infer(models, patch, hand, o, a);
    InferOptions same_cloud = o;
    same_cloud.collision_cloud = &patch;
    const InferResult same = infer(models, patch, hand, same_cloud, b);
    EXPECT_EQ(formats::grasp_plan_to_json(to_grasp_plan(plain, hand)), formats::grasp_plan_to_json(to_grasp_plan(same, hand)));
  }
  // W is soft (a cost, not a constraint): at the default α = 100 /m a 7 mm penetration costs
  // ~1 nat, less than the query density pays for the learned place, so on a smooth density
  // (K_Q = 4000) the grasp found stays ~7.4 mm through the plane at every seed;
  // only the sparse fixture's bumps let some runs find a clear spot. The search-level claim is
  // therefore made with a stiff W, α = 3000 /m (7 mm: e^21 nats): the plain grasp is then still
  // through the plane, and the blocked one mostly clear (checked over seeds 1–54).
  o.likelihood.collision_alpha = 3000.0;
  std::vector<double> plain_depth, blocked_depth;
  o.collision_cloud = nullptr;
  InferOptions with_plane = o;
  with_plane.collision_cloud = &plane;
  for (int seed = 1; seed <= kFlatPatchRuns; ++seed) {
    SCOPED_TRACE("inference seed " + std::to_string(seed));
    Rng a(seed), c(seed);
    const InferResult plain = infer(models, patch, hand, o, a);
    const InferResult blocked = infer(models, patch, hand, with_plane, c);
    ASSERT_FALSE(plain.grasps.empty());
    ASSERT_FALSE(blocked.grasps.empty());
    plain_depth.push_back(through_plane(plain.grasps.front()));
    blocked_depth.push_back(through_plane(blocked.grasps.front()));
    // The blocked grasp's W is computed against the plane, and W covers the final waypoint:
    // through the plane means W > 1 (the converse need not hold: W also scores the reach).
    if (blocked_depth.back() > 0.0) {
      EXPECT_GT(blocked.grasps.front().terms.collision, 0.0);
    }
  }
  EXPECT_GT(median(plain_depth), 0.005);
  EXPECT_LT(median(blocked_depth), 0.5 * median(plain_depth));
  // An empty or non-finite collision cloud is an error.
  cloud::PointCloud bad;
  o.collision_cloud = &bad;
  Rng d(5);
  EXPECT_THROW(infer(models, patch, hand, o, d), std::invalid_argument);
  bad.points.assign(3, Eigen::Vector3d(0, 0, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_THROW(infer(models, patch, hand, o, d), std::invalid_argument);
}

TEST(Infer, PlansThatStartInsideTheCloudArePruned) {
  // Every flat-patch reach starts with the tip 5 cm above its final place (2 cm above the
  // patch at z = 5 cm): near z = 12 cm. With W's cloud a plane there, the check keeps only
  // plans whose open hand at the first waypoint holds no plane point deeper than 1 mm
  // (depth by hand::max_penetration, the oracle written out in the Reachability test);
  // without it (∞) the same search returns plans that start inside the plane.
  const hand::HandModel hand = testing::tiny_hand();
  const learn::GraspModels models = tiny_models(hand);
  InferOptions o = flat_patch_options();
  const cloud::PointCloud patch = flat_cloud(0.05);
  const cloud::PointCloud start_plane = flat_cloud(0.12);
  o.collision_cloud = &start_plane;
  hand::HandData data(hand);
  auto start_depth = [&](const RankedGrasp& g) {
    hand::forward_kinematics(hand, data, g.warped.world_T_wrist[0], hand::free_space_closing(hand, 0.0));
    return hand::max_penetration(hand, data, start_plane.points).depth;
  };
  Rng a(5), b(5);
  const InferResult checked = infer(models, patch, hand, o, a);
  ASSERT_FALSE(checked.grasps.empty());
  for (const RankedGrasp& g : checked.grasps) EXPECT_LE(start_depth(g), 0.001);
  o.reachability.start_penetration = std::numeric_limits<double>::infinity();
  const InferResult unchecked = infer(models, patch, hand, o, b);
  ASSERT_FALSE(unchecked.grasps.empty());
  double deepest = 0.0;
  for (const RankedGrasp& g : unchecked.grasps) deepest = std::max(deepest, start_depth(g));
  EXPECT_GT(deepest, 0.005);
}

struct SoftHandData {
  hand::HandModel hand = hand::HandModel::softhand();
  learn::GraspModels models = testing::synthetic_models(hand, 2, 10, 1, 0.004);
  cloud::PointCloud cloud;
  SoftHandData() {
    const objects::Object mug = objects::make_object("mug_round");
    Rng rng(1);
    cloud = cloud::sense(objects::world_mesh(mug), objects::camera_looking_at(mug), rng).cloud;
  }
};

const SoftHandData& softhand_data() {
  static const SoftHandData d;
  return d;
}

TEST(Infer, SameSeedSameGraspPlanAndAValidPlan) {
  const SoftHandData& d = softhand_data();
  for (const bool across_types : {true, false}) {
    SCOPED_TRACE(across_types ? "across types" : "per type");
    InferOptions o = small_options();
    o.select_across_types = across_types;
    Rng a(11), b(11), c(12);
    o.threads = 0;
    const InferResult ra = infer(d.models, d.cloud, d.hand, o, a);
    o.threads = 1;
    o.query.threads = 1;
    const InferResult rb = infer(d.models, d.cloud, d.hand, o, b);
    const InferResult rc = infer(d.models, d.cloud, d.hand, o, c);
    const std::string ja = formats::grasp_plan_to_json(to_grasp_plan(ra, d.hand, "mug_round"));
    const std::string jb = formats::grasp_plan_to_json(to_grasp_plan(rb, d.hand, "mug_round"));
    const std::string jc = formats::grasp_plan_to_json(to_grasp_plan(rc, d.hand, "mug_round"));
    EXPECT_EQ(ja, jb) << "same seed, other thread counts";
    EXPECT_NE(ja, jc) << "another seed";
    std::ostringstream sa, sb;
    write_trace_csv(sa, ra);
    write_trace_csv(sb, rb);
    const std::string ta = sa.str(), tb = sb.str();
    EXPECT_EQ(ta, tb);
    EXPECT_EQ(ta.substr(0, 45), "type,step,temperature,evaluations,best,median");
    // 3 types × (80 steps + the initial row) + header; across types one search, on the first type.
    EXPECT_EQ(std::count(ta.begin(), ta.end(), '\n'), 1 + (across_types ? 1 : 3) * 81);
    // A valid plan that `basin execute` reads back: ranked, with the documented extras.
    ASSERT_FALSE(ra.grasps.empty());
    const hand::PointGrid grid(d.cloud.points);
    const formats::GraspPlan plan = formats::parse_grasp_plan(ja);
    ASSERT_EQ(plan.grasps.size(), ra.grasps.size());
    for (std::size_t i = 0; i < plan.grasps.size(); ++i) {
      const formats::Grasp& g = plan.grasps[i];
      EXPECT_NO_THROW(g.validate());
      EXPECT_EQ(g.type, ra.grasps[i].type);
      EXPECT_TRUE(g.has_score);
      EXPECT_DOUBLE_EQ(g.score, ra.grasps[i].likelihood());
      if (i > 0) {
        EXPECT_LE(g.score, plan.grasps[i - 1].score);
      }
      EXPECT_EQ(g.joint_names.size(), 19u);
      EXPECT_EQ(g.configuration.size(), 19);
      EXPECT_EQ(g.wrist_trajectory.size(), 10u);
      EXPECT_NEAR(g.duration(), 1.0, 1e-12);
      // The last wrist waypoint is the equilibrium wrist pose.
      EXPECT_LT((g.wrist_trajectory.back().world_T_wrist.position - ra.grasps[i].world_T_wrist.position).norm(), 1e-9);
      std::vector<std::string> keys;
      for (const auto& [k, v] : g.extra) keys.push_back(k);
      for (const char* k : {"example", "trajectory", "likelihood", "terms", "wrist_pose", "seed"})
        EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
      // Reachable: the hand never below the table by more than the margin, and it starts
      // clear of the cloud.
      EXPECT_TRUE(reachable(d.hand, ra.grasps[i].warped, o.reachability, Eigen::Vector3d(0, 0, 0.05), nullptr, &grid));
    }
    int survivors = 0;
    for (const TypeReport& t : ra.types) {
      EXPECT_EQ(t.seeds, 200);
      if (!across_types) {
        EXPECT_EQ(t.survivors, 2);  // 200 → 20 at step 1 → 2 at step 50
      }
      survivors += t.survivors;
    }
    EXPECT_EQ(survivors, 6);  // across types: 600 → 60 → 6, shared as the ranks fall
  }
}

TEST(Infer, SelectionAcrossTypesKeepsTheBestOfEveryTypeTogether) {
  // The paper's selection (Sec. VI.E): at a selection step all types' candidates are ranked
  // together by Eq. 24 with W. Oracle: one annealing step then the selection; the same run
  // keeping everything (keep 1) lists all 600 candidates (3 types x 200) with the same streams,
  // and the survivors at keep 0.1 must be exactly its 60 best (the unreachable rank last).
  const SoftHandData& d = softhand_data();
  InferOptions o = small_options();
  o.select_across_types = true;
  o.steps = 1;
  o.selection_steps = {1};
  o.top = 100000;
  o.selection_keep = 1.0;
  Rng a(5), b(5);
  const InferResult all = infer(d.models, d.cloud, d.hand, o, a);
  o.selection_keep = 0.1;
  o.threads = 1;  // and another thread count
  const InferResult kept = infer(d.models, d.cloud, d.hand, o, b);
  ASSERT_EQ(all.ranked, 600);
  ASSERT_EQ(kept.ranked, 60);
  const std::size_t reachable = all.grasps.size();
  ASSERT_GT(reachable, 60u) << "the fixture should leave more than 60 reachable candidates";
  ASSERT_EQ(kept.grasps.size(), 60u);
  std::map<std::string, int> per_type;
  for (std::size_t i = 0; i < 60; ++i) {
    EXPECT_EQ(kept.grasps[i].type, all.grasps[i].type) << i;
    EXPECT_EQ(kept.grasps[i].seed, all.grasps[i].seed) << i;
    EXPECT_EQ(kept.grasps[i].cost, all.grasps[i].cost) << i;
    ++per_type[kept.grasps[i].type];
  }
  // Not 20 of each, as a selection per type would keep.
  bool uneven = false;
  for (const TypeReport& t : kept.types) uneven = uneven || t.survivors != 20;
  EXPECT_TRUE(uneven);
  for (const TypeReport& t : kept.types) EXPECT_EQ(t.survivors, per_type[t.type]) << t.type;
  // The one search's trace is reported once (on the first type): its 1 step + the initial row.
  std::ostringstream trace;
  write_trace_csv(trace, kept);
  const std::string text = trace.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 2);
}

TEST(Candidates, TheSetIsWhatInferSearchesAndDecodesItsGrasps) {
  // Oracle: infer() itself. The CandidateSet of the same options and seed holds the problems
  // infer() searched: decoding each survivor's x on its candidate gives infer()'s grasp bit for
  // bit; at the seeds the problem's value is config + query (Eq. 21) of the decoded terms and
  // the selection cost is their Eq. 24 with W, or +∞ where the plan is unreachable.
  const SoftHandData& d = softhand_data();
  InferOptions o = small_options();
  o.steps = 1;
  o.selection_steps = {1};
  o.top = 100000;
  o.selection_keep = 1.0;
  Rng a(5);
  const InferResult all = infer(d.models, d.cloud, d.hand, o, a);
  const CandidateSet set(d.models, d.cloud, d.hand, o, Rng(5));
  ASSERT_EQ(set.types(), 3u);
  ASSERT_EQ(set.size(), 600u);
  EXPECT_EQ(set.n_q_max(), all.n_q_max);
  EXPECT_EQ(set.object().features.size(), all.object_features);
  for (std::size_t k = 0; k < set.types(); ++k) {
    EXPECT_EQ(set.first(k), 200 * k);
    EXPECT_EQ(set.count(k), 200u);
    EXPECT_EQ(set.report(k).seeds, 200);
    EXPECT_EQ(set.report(k).type, d.models.types[static_cast<std::size_t>(set.type_index(k))].name);
    EXPECT_EQ(set.slot_of(set.first(k) + 199), k);
  }
  ASSERT_FALSE(all.grasps.empty());
  for (const RankedGrasp& g : all.grasps) {
    std::size_t k = 0;
    while (set.type_index(k) != g.type_index) ++k;
    bool ok = false;
    const RankedGrasp decoded = set.grasp(set.first(k) + static_cast<std::size_t>(g.seed), g.x, &ok);
    EXPECT_TRUE(ok);
    EXPECT_EQ(decoded.cost, g.cost);
    EXPECT_EQ(decoded.type, g.type);
    EXPECT_EQ(decoded.example, g.example);
    EXPECT_EQ(decoded.world_T_wrist.position, g.world_T_wrist.position);
    EXPECT_EQ(decoded.configuration, g.configuration);
  }
  int unreachable = 0;
  for (std::size_t i = 0; i < set.size(); i += 7) {
    const Eigen::VectorXd& x = set.start(i);
    const double value = set.problem(i).value(x);
    bool ok = false;
    const RankedGrasp g = set.grasp(i, x, &ok);
    EXPECT_NEAR(value, g.terms.config + g.terms.query, 1e-9 * (1 + std::abs(value))) << i;
    EXPECT_LT((g.world_T_wrist.position - set.seed(i).world_T_wrist.position).norm(), 1e-12) << i;
    EXPECT_EQ(ok, set.reachable(i, x)) << i;
    const double selection = set.selection_cost(i, x, value);
    if (ok) {
      EXPECT_NEAR(selection, g.cost, 1e-9 * (1 + std::abs(g.cost))) << i;
    } else {
      ++unreachable;
      EXPECT_EQ(selection, std::numeric_limits<double>::infinity()) << i;
    }
  }
  EXPECT_GT(unreachable, 0) << "the fixture should leave some seeds unreachable";
  EXPECT_THROW(CandidateSet(d.models, cloud::PointCloud{}, d.hand, o, Rng(5)), std::invalid_argument);
}

TEST(Infer, ReachableDuringSearchKeepsEverySurvivorReachable) {
  // ReachabilityOptions::during_search refuses annealing proposals whose plan is unreachable.
  // Oracle: step 5's own test on every survivor. Without the constraint the annealing after
  // step 50 walks some survivors out of reach (the fixture is chosen so that it does);
  // with it none, in both selections, and the ranking still holds reachable grasps only.
  const SoftHandData& d = softhand_data();
  for (const bool across_types : {true, false}) {
    SCOPED_TRACE(across_types ? "across types" : "per type");
    InferOptions o = small_options();
    o.select_across_types = across_types;
    o.top = 100000;
    o.seeds = 1000;
    o.steps = 300;
    Rng a(21), b(21);
    const InferResult free = infer(d.models, d.cloud, d.hand, o, a);
    o.reachability.during_search = true;
    const InferResult fenced = infer(d.models, d.cloud, d.hand, o, b);
    EXPECT_GT(free.unreachable, 0) << "the fixture should walk some survivors out of reach";
    EXPECT_EQ(fenced.unreachable, 0);
    EXPECT_EQ(fenced.ranked, free.ranked);
    EXPECT_EQ(static_cast<int>(fenced.grasps.size()), fenced.ranked);
    const hand::PointGrid grid(d.cloud.points);
    for (const RankedGrasp& g : fenced.grasps)
      EXPECT_TRUE(reachable(d.hand, g.warped, o.reachability, Eigen::Vector3d(0, 0, 0.05), nullptr, &grid));
  }
}

TEST(Infer, WithOneTypeBothSelectionsAreTheSameSearch) {
  const SoftHandData& d = softhand_data();
  InferOptions o = small_options();
  o.types = {d.models.types[1].name};
  Rng a(7), b(7);
  o.select_across_types = false;
  const InferResult per_type = infer(d.models, d.cloud, d.hand, o, a);
  o.select_across_types = true;
  const InferResult across = infer(d.models, d.cloud, d.hand, o, b);
  ASSERT_FALSE(per_type.grasps.empty());
  EXPECT_EQ(formats::grasp_plan_to_json(to_grasp_plan(per_type, d.hand, "mug_round")),
            formats::grasp_plan_to_json(to_grasp_plan(across, d.hand, "mug_round")));
}

TEST(Infer, BadInputsGiveClearErrors) {
  const SoftHandData& d = softhand_data();
  InferOptions o = small_options();
  Rng rng(1);
  // Too few points.
  cloud::PointCloud few;
  few.points.assign(d.cloud.points.begin(), d.cloud.points.begin() + 50);
  try {
    infer(d.models, few, d.hand, o, rng);
    FAIL() << "no error for a 50-point cloud";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("50 points"), std::string::npos) << e.what();
  }
  // Models for another hand: joint names differ, or fewer joints.
  learn::GraspModels other = d.models;
  other.joint_names[3] = "some_other_joint";
  try {
    infer(other, d.cloud, d.hand, o, rng);
    FAIL() << "no error for models of another hand";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("some_other_joint"), std::string::npos) << e.what();
  }
  EXPECT_THROW(infer(d.models, d.cloud, testing::tiny_hand(), o, rng), std::invalid_argument);
  other = d.models;
  other.types[0].examples[0].contact_models[0].link_name = "no_such_link";
  EXPECT_THROW(check_models_match_hand(other, d.hand), std::invalid_argument);
  // An unknown grasp type, bad options.
  o.types = {"power"};
  EXPECT_THROW(infer(d.models, d.cloud, d.hand, o, rng), std::invalid_argument);
  o = small_options();
  o.selection_steps = {1, 500};
  EXPECT_THROW(infer(d.models, d.cloud, d.hand, o, rng), std::invalid_argument);
  o = small_options();
  o.seeds = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(Infer, ShippedModelsGraspTheMug) {
  const std::string demos = std::string(BASIN_DATA_DIR) + "/demos";
  if (!std::filesystem::exists(demos + "/demos.json"))
    GTEST_SKIP() << "data/demos/demos.json does not exist yet (the demonstration set is generated separately)";
  const hand::HandModel hand = hand::HandModel::softhand();
  const learn::GraspModels models = learn::learn_models(demos, hand);
  InferOptions o = small_options();
  Rng rng(1);
  const InferResult r = infer(models, softhand_data().cloud, hand, o, rng);
  ASSERT_FALSE(r.grasps.empty());
  EXPECT_TRUE(std::isfinite(r.grasps.front().cost));
}

}  // namespace
}  // namespace basin::infer

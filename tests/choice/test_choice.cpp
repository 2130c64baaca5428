// The choice after inference: the choice rule against a brute force, the verification on a
// proxy against trials run here, the refinement's variants against their formulas, the
// options' validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "basin/choice/choice.hpp"
#include "basin/cloud/sensor.hpp"
#include "basin/core/rng.hpp"
#include "basin/learn/learner.hpp"
#include "basin/objects/proxy.hpp"
#include "basin/sim/trial.hpp"

namespace basin::choice {
namespace {

// Inference at the small workload of the experiment's tests (200 seeds a type, 1 000 query
// kernels, 20 annealing steps, one selection step) and a short lift test: seconds a trial.
infer::InferOptions small_inference() {
  infer::InferOptions o;
  o.seeds = 200;
  o.query.kernels = 1000;
  o.steps = 20;
  o.selection_steps = {1};
  return o;
}

sim::TrialOptions short_lift_test() {
  sim::TrialOptions o;
  o.disturbances = false;
  o.hold_duration = 0.2;
  o.lift_duration = 0.2;
  return o;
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
  infer::InferOptions io = small_inference();
  io.top = 4;
  const learn::GraspModels models = learn::learn_models(std::string(BASIN_DATA_DIR) + "/demos", hand);
  const objects::Object placed = objects::make_object("tumbler");  // at its rest pose
  Rng sense_rng(1), plan_rng(2);
  const cloud::SensedCloud sensed =
      cloud::sense(objects::world_mesh(placed), objects::camera_looking_at(placed, cloud::CameraParams{}), sense_rng);
  const infer::InferResult result = infer::infer(models, sensed.cloud, hand, io, plan_rng);
  ASSERT_GE(result.grasps.size(), 3u);
  const sim::GraspPlan plan = infer::to_grasp_plan(result, hand, "tumbler", sim::MotorProfile::kCloseAfterArrival);
  std::vector<sim::Grasp> grasps = {plan.grasps[0]};
  for (auto& w : grasps[0].wrist_trajectory) w.world_T_wrist.position.z() += 0.5;  // in the air
  for (std::size_t i : {1u, 0u, 2u}) grasps.push_back(plan.grasps[i]);
  const objects::Object proxy = objects::proxy_from_cloud(sensed.cloud);
  ProxyCheck check;
  check.errors = 2;
  const Rng errors(11);
  sim::TrialOptions lift = short_lift_test();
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
  ChoiceOptions o;
  o.refine_offset_m = 0.01;
  o.refine_turn_rad = a;
  EXPECT_NO_THROW(o.validate());
  o.refine_turn_rad = std::numeric_limits<double>::infinity();
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.refine_turn_rad = a;
  o.refine_offset_m = 0.0;  // turns without the moves: refused
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

// The candidates: the first max(verify_top, audit_top) ranked grasps, or with verify_per_type
// the best N of each type in rank order, as many; inference then keeps every ranked grasp.
TEST(Candidates, TheFirstRankedOrTheBestOfEachType) {
  infer::InferResult result;
  for (const char* type : {"rim", "rim", "pinch", "rim", "handle", "pinch", "rim"}) {
    infer::RankedGrasp g;
    g.type = type;
    result.grasps.push_back(g);
  }
  ChoiceOptions o;
  EXPECT_TRUE(candidate_ranks(result, o).empty());
  o.verify_top = 3;
  EXPECT_EQ(candidate_ranks(result, o), (std::vector<std::size_t>{0, 1, 2}));
  o.audit_top = 5;
  EXPECT_EQ(candidate_ranks(result, o), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  o.audit_top = 0;
  o.verify_top = 10;  // capped by the ranking
  EXPECT_EQ(candidate_ranks(result, o).size(), result.grasps.size());
  o.verify_per_type = 1;
  EXPECT_EQ(candidate_ranks(result, o), (std::vector<std::size_t>{0, 2, 4}));
  o.verify_per_type = 2;
  EXPECT_EQ(candidate_ranks(result, o), (std::vector<std::size_t>{0, 1, 2, 4, 5}));
  o.verify_top = 4;  // verify_top still caps the candidates
  EXPECT_EQ(candidate_ranks(result, o), (std::vector<std::size_t>{0, 1, 2, 4}));
  infer::InferOptions io;
  io.top = 7;
  EXPECT_EQ(inference_for(io, o).top, std::numeric_limits<int>::max());
  o.verify_per_type = 0;
  EXPECT_EQ(inference_for(io, o).top, 7);
}

// ChoiceOptions::validate refuses every bad field with a message naming the field and the
// value; the defaults (every step off) and a full setting are valid.
TEST(ChoiceOptions, ValidateNamesTheFieldAndTheValue) {
  auto message = [](const ChoiceOptions& o) -> std::string {
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  ChoiceOptions ok;
  EXPECT_EQ(message(ok), "");
  EXPECT_FALSE(ok.any());
  ok.verify_top = 5;
  ok.verify.errors = 2;
  ok.verify_per_type = 1;
  ok.audit_top = 3;
  ok.refine_offset_m = 0.02;
  ok.refine_turn_rad = 0.1;
  ok.refine.margin = 0.5;
  ok.refine.light = 0.3;
  EXPECT_EQ(message(ok), "");
  EXPECT_TRUE(ok.verifies() && ok.audits() && ok.refines() && ok.any());
  const double nan = std::nan("");
  struct Case {
    std::function<void(ChoiceOptions&)> set;
    std::string field, value;
  };
  const std::vector<Case> cases = {
      {[](ChoiceOptions& o) { o.verify_top = -1; }, "choice: verify_top", "-1"},
      {[](ChoiceOptions& o) { o.verify_per_type = -2; }, "choice: verify_per_type", "-2"},
      {[](ChoiceOptions& o) { o.audit_top = -3; }, "choice: audit_top", "-3"},
      {[](ChoiceOptions& o) { o.refine_offset_m = -0.01; }, "choice: refine_offset_m", "-0.01"},
      {[&](ChoiceOptions& o) { o.refine_offset_m = nan; }, "choice: refine_offset_m", "nan"},
      {[](ChoiceOptions& o) { o.refine_turn_rad = 4.0; }, "choice: refine_turn_rad", "4"},
      {[](ChoiceOptions& o) { o.refine_turn_rad = -0.5; }, "choice: refine_turn_rad", "-0.5"},
      {[](ChoiceOptions& o) { o.verify.errors = -1; }, "choice: verify.errors", "-1"},
      {[&](ChoiceOptions& o) { o.verify.error_m = nan; }, "choice: verify.error_m", "nan"},
      {[](ChoiceOptions& o) { o.verify.error_rad = -0.1; }, "choice: verify.error_rad", "-0.1"},
      {[](ChoiceOptions& o) { o.verify.margin = 1.5; }, "choice: verify.margin", "1.5"},
      {[](ChoiceOptions& o) { o.refine.light = 2.0; }, "choice: refine.light", "2"},
      {[](ChoiceOptions& o) { o.refine.errors = -4; }, "choice: refine.errors", "-4"},
      {[](ChoiceOptions& o) { o.proxy.band = -1.0; }, "band", "-1"},
  };
  for (const Case& c : cases) {
    ChoiceOptions o = ok;
    c.set(o);
    const std::string m = message(o);
    SCOPED_TRACE(c.field + " " + c.value + ": '" + m + "'");
    EXPECT_NE(m.find(c.field), std::string::npos);
    EXPECT_NE(m.find("got " + c.value), std::string::npos);
  }
  ChoiceOptions turns = ok;  // the turns extend the moves: not without them
  turns.refine_offset_m = 0.0;
  const std::string m = message(turns);
  EXPECT_NE(m.find("refine_turn_rad"), std::string::npos) << m;
  EXPECT_NE(m.find("refine_offset_m"), std::string::npos) << m;
}

}  // namespace
}  // namespace basin::choice

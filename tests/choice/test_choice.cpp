// The choice after inference: the choice rule against a brute force, the verification on a
// proxy against trials run here, the refinement's variants against their formulas, the
// options' validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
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

// The choice rule restated as a brute force over a table of outcomes (table[i][j]: whether
// grasp i's trial j lifted): the grasps tried are the prefix up to the first that lifts every
// time; among them the highest score wins, then the better rank.
ProxyChoice brute_force_choice(const std::vector<std::vector<bool>>& table) {
  std::vector<int> score;
  ProxyChoice c;
  for (const auto& row : table) {
    const int s = static_cast<int>(std::count(row.begin(), row.end(), true));
    score.push_back(s);
    c.tried += static_cast<int>(row.size());
    if (s == static_cast<int>(row.size())) break;
  }
  for (std::size_t i = 0; i < score.size(); ++i)
    if (score[i] > c.score) {
      c.index = i;
      c.score = score[i];
    }
  return c;
}

// choose_by_trials against the brute force on 4000 random outcome tables (1-5 grasps, 1-3
// trials each): the same choice and score, its calls in order, and never more trials.
TEST(Verification, ChoiceRuleMatchesTheBruteForceOnRandomTables) {
  Rng rng(2025);
  int skipped = 0;
  for (int n = 0; n < 4000; ++n) {
    const std::size_t k = 1 + rng.index(5);
    const int per = 1 + static_cast<int>(rng.index(3));
    std::vector<std::vector<bool>> table(k, std::vector<bool>(static_cast<std::size_t>(per)));
    for (auto& row : table)
      for (std::size_t j = 0; j < row.size(); ++j) row[j] = rng.uniform() < 0.7;
    std::vector<std::pair<std::size_t, int>> calls;
    const ProxyChoice got = choose_by_trials(k, per, [&](std::size_t i, int j) {
      calls.emplace_back(i, j);
      return static_cast<bool>(table[i][static_cast<std::size_t>(j)]);
    });
    const ProxyChoice want = brute_force_choice(table);
    ASSERT_EQ(got.index, want.index) << "table " << n;
    EXPECT_EQ(got.score, want.score);
    EXPECT_EQ(got.tried, static_cast<int>(calls.size()));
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
  }
  EXPECT_GT(skipped, 100);  // the fixture exercises the skipping
}

// The robust verification (ProxyCheck::errors > 0): the choice against a brute-force
// oracle that scores every grasp itself (its planned trial plus its E error trials, the
// errors drawn from errors.split(rank) in order): the highest score wins, ties to the better
// rank, the trials stop at a full score, and `tried` counts them. A grasp far above the
// object (it closes in the air, score 0) is put first so that the choice has to move, and the
// ranked grasps follow in the order 1, 0, 2, where the first that lifts the proxy is not the
// one that lifts it most often (scores 0, 1, 2, 3 when written).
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
  const formats::GraspPlan plan = infer::to_grasp_plan(result, hand, "tumbler", formats::MotorProfile::kCloseAfterArrival);
  std::vector<formats::Grasp> grasps = {plan.grasps[0]};
  for (auto& w : grasps[0].wrist_trajectory) w.world_T_wrist.position.z() += 0.5;  // in the air
  for (std::size_t i : {1u, 0u, 2u}) grasps.push_back(plan.grasps[i]);
  const objects::Object proxy = objects::proxy_from_cloud(sensed.cloud);
  ProxyCheck check;
  check.errors = 2;
  const Rng errors(11);
  sim::TrialOptions lift = short_lift_test();
  lift.record_interval = 0.0;
  std::vector<int> score, planned;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    Rng rng = errors.split(i);
    planned.push_back(sim::run_trial(hand, proxy, grasps[i], lift).success_lift);
    int s = planned.back();
    for (int e = 0; e < check.errors; ++e)
      s += sim::run_trial(hand, proxy,
                          formats::with_wrist_error(grasps[i], formats::random_wrist_error(check.error_m, check.error_rad, rng)), lift)
               .success_lift;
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
  for (auto bad : {ProxyCheck{-1}, ProxyCheck{1, std::nan(""), 0.01}, ProxyCheck{1, 0.003, -0.1}}) {
    EXPECT_THROW(bad.validate(), std::invalid_argument);
    EXPECT_THROW(choose_on_proxy(hand, proxy, grasps, 1, lift, bad, errors), std::invalid_argument);
  }
}

// The local refinement's plans: the plan itself, then moved by exactly +-d along each axis of
// its final wrist frame, every waypoint by the same vector, orientations and motor unchanged.
TEST(Refinement, VariantsMoveTheWholeTrajectoryAlongTheFinalWristAxes) {
  formats::Grasp g;
  g.type = "rim";
  const Eigen::Quaterniond q_end(Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()));
  for (int k = 0; k < 4; ++k) {
    const Eigen::Quaterniond qk = k == 3 ? q_end : Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * k, Eigen::Vector3d::UnitX()));
    g.wrist_trajectory.push_back({0.5 * k, Pose(Eigen::Vector3d(0.1 * k, -0.05, 0.4 - 0.03 * k), qk)});
    g.motor.push_back({0.5 * k, 0.25 * k});
  }
  const double d = 0.01;
  const std::vector<formats::Grasp> v = refinement_variants(g, d);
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
  EXPECT_STREQ(refinement_variant_name(0), "the plan itself");
  EXPECT_STREQ(refinement_variant_name(1), "+x");
  EXPECT_STREQ(refinement_variant_name(kMaxRefinementVariant), "-z");
  EXPECT_EQ(static_cast<std::size_t>(kMaxRefinementVariant) + 1, v.size());
  EXPECT_THROW(refinement_variant_name(kMaxRefinementVariant + 1), std::invalid_argument);
  EXPECT_THROW(refinement_variant_name(-1), std::invalid_argument);
}

// The candidates: the first max(verify_top, audit_top) ranked grasps.
TEST(Candidates, TheFirstRanked) {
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
  ok.audit_top = 3;
  ok.refine_offset_m = 0.02;
  ok.refine.errors = 4;
  EXPECT_EQ(message(ok), "");
  EXPECT_TRUE(ok.verifies() && ok.audits() && ok.refines() && ok.any());
  const double nan = std::nan("");
  struct Case {
    std::function<void(ChoiceOptions&)> set;
    std::string field, value;
  };
  const std::vector<Case> cases = {
      {[](ChoiceOptions& o) { o.verify_top = -1; }, "choice: verify_top", "-1"},
      {[](ChoiceOptions& o) { o.audit_top = -3; }, "choice: audit_top", "-3"},
      {[](ChoiceOptions& o) { o.refine_offset_m = -0.01; }, "choice: refine_offset_m", "-0.01"},
      {[&](ChoiceOptions& o) { o.refine_offset_m = nan; }, "choice: refine_offset_m", "nan"},
      {[](ChoiceOptions& o) { o.refine.errors = -4; }, "choice: refine.errors", "-4"},
      {[&](ChoiceOptions& o) { o.refine.error_m = nan; }, "choice: refine.error_m", "nan"},
      {[](ChoiceOptions& o) { o.refine.error_rad = -0.1; }, "choice: refine.error_rad", "-0.1"},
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
}

}  // namespace
}  // namespace basin::choice

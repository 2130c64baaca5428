// The rest rule (sim/trial.hpp, RestRule): the detector on synthetic series, the bound it
// relies on, determinism, and the shortcut against the long path — the same trials run with
// every phase at its full duration give the same verdicts, and measures within the rule's
// bound (drift rate × the time the shortcut skipped).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "basin/formats/demo_set.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/trial.hpp"
#include "sim_test_util.hpp"

namespace basin::sim {
namespace {

const hand::HandModel& softhand() {
  static const hand::HandModel model = hand::HandModel::softhand();
  return model;
}

// A synthetic series: the object creeps along x in the wrist frame at a rate that slows down,
// chatters by less than the tolerance, then one jump; the joints and the rotation hold still
// unless a case moves them.
TEST(RestDetector, AnchorsTheWindowAndRestartsOnEveryDeparture) {
  RestRule rule;
  rule.window = 0.005;  // 5 steps of 1 ms
  rule.position_tolerance = 1e-4;
  rule.rotation_tolerance_deg = 0.1;
  rule.joint_tolerance = 1e-3;
  RestDetector rest(rule, 0.001);
  EXPECT_EQ(rest.window_steps(), 5);
  EXPECT_EQ(rest.quiet_steps(), -1);
  const Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(3);
  // x (mm) per step: moving 0.5 mm a step, then chatter within 0.1 mm of 2.0, one jump to 3.0,
  // then still. The anchor is the first sample of each quiet stretch.
  const double x_mm[] = {0.0, 0.5, 1.0, 1.5, 2.0, 2.05, 1.95, 2.08, 1.99, 2.02, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0};
  std::vector<int> at_rest_steps;
  for (int k = 0; k < 16; ++k)
    if (rest.update(Eigen::Vector3d(1e-3 * x_mm[k], 0, 0), r, q)) at_rest_steps.push_back(k);
  // Anchor at step 4 (2.0 mm): steps 5..9 are five within 0.1 mm; the jump re-anchors at 10,
  // and 11..15 are five more.
  EXPECT_EQ(at_rest_steps, (std::vector<int>{9, 15}));
  // Each tolerance on its own breaks the window: a creep of 0.6 × tolerance a step leaves the
  // anchor's ball every second step.
  for (int which = 0; which < 3; ++which) {
    rest.reset();
    bool any = false;
    for (int k = 0; k < 20; ++k) {
      const double u = 0.6 * k;
      const Eigen::Vector3d p(which == 0 ? u * 1e-4 : 0.0, 0, 0);
      const Eigen::Quaterniond rk(Eigen::AngleAxisd(which == 1 ? u * 0.1 * M_PI / 180.0 : 0.0, Eigen::Vector3d::UnitZ()));
      const Eigen::VectorXd qk = Eigen::VectorXd::Constant(3, which == 2 ? u * 1e-3 : 0.0);
      any = any || rest.update(p, rk, qk);
    }
    EXPECT_FALSE(any) << "tolerance " << which;
  }
  // A non-finite sample is not at rest and restarts the window.
  rest.reset();
  for (int k = 0; k < 4; ++k) rest.update(Eigen::Vector3d::Zero(), r, q);
  EXPECT_EQ(rest.quiet_steps(), 3);
  EXPECT_FALSE(rest.update(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0), r, q));
  EXPECT_EQ(rest.quiet_steps(), -1);
}

TEST(RestDetector, StaysBelowIsTheLinearBound) {
  EXPECT_TRUE(RestDetector::stays_below(0.048, 1e-3, 1.9, 0.05));   // 0.0499 < 0.05
  EXPECT_FALSE(RestDetector::stays_below(0.049, 1e-3, 1.0, 0.05));  // 0.05 is a failure
  EXPECT_TRUE(RestDetector::stays_below(14.0, 0.5, 1.9, 15.0));
  EXPECT_FALSE(RestDetector::stays_below(14.5, 0.5, 1.0, 15.0));
  RestRule rule;
  EXPECT_DOUBLE_EQ(rule.drift_rate_m(), 2.0 * rule.position_tolerance / rule.window);
  EXPECT_DOUBLE_EQ(rule.drift_rate_deg(), 2.0 * rule.rotation_tolerance_deg / rule.window);
}

TEST(RestRule, ValidateNamesTheField) {
  RestRule rule;
  EXPECT_NO_THROW(rule.validate());
  rule.window = 0.0;
  try {
    rule.validate();
    FAIL() << "window 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("window"), std::string::npos) << e.what();
  }
  rule = RestRule{};
  rule.joint_tolerance = std::numeric_limits<double>::infinity();
  EXPECT_THROW(rule.validate(), std::invalid_argument);
  TrialOptions options;
  options.rest.position_tolerance = -1.0;
  EXPECT_THROW(options.validate(), std::invalid_argument);
}

// Runs the trial twice, with the rest rule and with every phase at its full duration, and
// checks the verdicts are the same and the measures within the rule's bound.
void expect_same_verdicts(const objects::Object& object, const formats::Grasp& grasp, TrialOptions options, bool expect_shortcut) {
  options.record_interval = 0.0;
  options.rest.enabled = false;
  const TrialResult full = run_trial(softhand(), object, grasp, options);
  options.rest.enabled = true;
  const TrialResult fast = run_trial(softhand(), object, grasp, options);
  ASSERT_TRUE(full.stable) << full.reason;
  EXPECT_EQ(fast.success_lift, full.success_lift);
  EXPECT_EQ(fast.success_strict, full.success_strict);
  EXPECT_EQ(fast.held, full.held);
  EXPECT_EQ(fast.stable, full.stable);
  EXPECT_EQ(full.ended_at_rest, 0);
  if (expect_shortcut) {
    EXPECT_GT(fast.ended_at_rest, 0);
    EXPECT_LT(fast.steps, full.steps);
  }
  // Up to the end of the hold's first step the two runs are the same run, bit for bit.
  EXPECT_EQ(fast.seat_displacement_m, full.seat_displacement_m);
  EXPECT_EQ(fast.seat_rotation_deg, full.seat_rotation_deg);
  const double bound_m = options.rest.drift_rate_m() * options.hold_duration;
  const double bound_deg = options.rest.drift_rate_deg() * options.hold_duration;
  EXPECT_LE(fast.displacement_m, full.displacement_m);  // a maximum over fewer steps
  EXPECT_NEAR(fast.displacement_m, full.displacement_m, bound_m);
  EXPECT_NEAR(fast.rotation_deg, full.rotation_deg, bound_deg);
  ASSERT_EQ(fast.disturbances.size(), full.disturbances.size());
  for (std::size_t k = 0; k < full.disturbances.size(); ++k) {
    EXPECT_EQ(fast.disturbances[k].success, full.disturbances[k].success) << "disturbance " << k;
    EXPECT_NEAR(fast.disturbances[k].displacement_m, full.disturbances[k].displacement_m, bound_m) << "disturbance " << k;
    EXPECT_NEAR(fast.disturbances[k].rotation_deg, full.disturbances[k].rotation_deg, bound_deg) << "disturbance " << k;
  }
  if (!full.success_strict) {
    EXPECT_EQ(fast.reason.substr(0, 12), full.reason.substr(0, 12)) << fast.reason << " / " << full.reason;
  }
}

// The known-good handle grasp: lifts, holds, resists all six disturbances; every phase the
// rule may end ends early.
TEST(RestRule, SameVerdictsAsFullPhasesOnTheSaucepanHandle) {
  const objects::Object pan = objects::make_object("saucepan");
  expect_same_verdicts(pan, test::saucepan_handle_grasp(), TrialOptions{}, true);
}

// With the rule the trial stays deterministic: the same strict trial twice gives the same
// steps, phases ended and measures, bit for bit.
TEST(RestRule, Deterministic) {
  const objects::Object pan = objects::make_object("saucepan");
  TrialOptions options;
  options.record_interval = 0.0;
  const TrialResult a = run_trial(softhand(), pan, test::saucepan_handle_grasp(), options);
  const TrialResult b = run_trial(softhand(), pan, test::saucepan_handle_grasp(), options);
  EXPECT_GT(a.ended_at_rest, 0);
  EXPECT_EQ(a.ended_at_rest, b.ended_at_rest);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.displacement_m, b.displacement_m);
  EXPECT_EQ(a.rotation_deg, b.rotation_deg);
  EXPECT_EQ(a.reason, b.reason);
  ASSERT_EQ(a.disturbances.size(), b.disturbances.size());
  for (std::size_t k = 0; k < a.disturbances.size(); ++k) {
    EXPECT_EQ(a.disturbances[k].steps, b.disturbances[k].steps) << k;
    EXPECT_EQ(a.disturbances[k].displacement_m, b.disturbances[k].displacement_m) << k;
    EXPECT_EQ(a.disturbances[k].rotation_deg, b.disturbances[k].rotation_deg) << k;
  }
}

// The open hand leaves the saucepan on the table: success_lift fails at the hold's first
// steps, held goes on (the pan lies still, the palm too) until the rule ends the hold.
TEST(RestRule, SameVerdictsAsFullPhasesWhenThePanStaysBehind) {
  const objects::Object pan = objects::make_object("saucepan");
  TrialOptions options;
  options.close_motor = 0.0;
  options.disturbances = false;
  expect_same_verdicts(pan, test::saucepan_handle_grasp(0.08, 0.0), options, true);
}

// The shipped demonstrations' first rim example under the default contact model (the lift
// test), whatever its verdict (the handle's is the saucepan test above; the colander's 152
// shapes make every colander trial slow, so one).
TEST(RestRule, SameVerdictsAsFullPhasesOnAShippedDemo) {
  const formats::DemoSet set = formats::load_demo_set(std::string(BASIN_DATA_DIR) + "/demos/demos.json");
  for (const char* type : {"rim"}) {
    const formats::DemoExample* e = set.of_type(type).front();
    const formats::DemoTrajectory& t = e->bundle.front();
    formats::Grasp g;
    g.type = e->type;
    for (std::size_t i = 0; i < t.size(); ++i) {
      g.wrist_trajectory.push_back({t.t[i], t.world_T_wrist[i]});
      g.motor.push_back({t.t[i], std::min(1.0, std::max(0.0, t.motor[i]))});
    }
    SCOPED_TRACE(type);
    TrialOptions options;
    options.disturbances = false;
    expect_same_verdicts(objects::make_object(e->object), g, options, false);
  }
}

}  // namespace
}  // namespace basin::sim

// Grasp trials: a known-good handle grasp holds (and strictly), the open hand does not,
// same inputs give the same trajectory bit for bit, random reaches near an object never
// produce NaN or a crash, an absurd time step is reported as a failed trial.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "basin/core/rng.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/trial.hpp"
#include "sim_test_util.hpp"

namespace basin::sim {
namespace {

const hand::HandModel& softhand() {
  static const hand::HandModel model = hand::HandModel::softhand();
  return model;
}
const objects::Object& saucepan() {
  static const objects::Object pan = objects::make_object("saucepan");
  return pan;
}

bool finite_pose(const Pose& p) { return p.position.allFinite() && p.rotation.coeffs().allFinite(); }

// The full protocol on a known-good grasp: it lifts, holds and resists all six
// disturbances; the equilibrium is recorded with contacts on several links.
// Every phase runs for its full duration here (no rest rule; test_rest_rule.cpp has it).
TEST(Trial, HandleGraspHoldsUnderDisturbances) {
  TrialOptions options;
  options.rest.enabled = false;
  const TrialResult r = run_trial(softhand(), saucepan(), test::saucepan_handle_grasp(), options);
  EXPECT_TRUE(r.stable) << r.reason;
  EXPECT_TRUE(r.success_lift) << r.reason;
  EXPECT_TRUE(r.success_strict) << r.reason;
  EXPECT_TRUE(r.reason.empty()) << r.reason;
  EXPECT_LT(r.displacement_m, 0.05);
  EXPECT_LT(r.rotation_deg, 15.0);
  ASSERT_EQ(r.disturbances.size(), 6u);
  for (const DisturbanceResult& d : r.disturbances) EXPECT_TRUE(d.success);
  ASSERT_TRUE(r.equilibrium.valid);
  int links_in_contact = 0;
  for (int c : r.equilibrium.contacts_per_link) links_in_contact += c > 0 ? 1 : 0;
  EXPECT_GE(links_in_contact, 4);
  EXPECT_DOUBLE_EQ(r.equilibrium.motor, 1.0);
  // The object went up with the hand: 0.2 m above its rest height at the end.
  EXPECT_NEAR(r.trajectory.back().world_T_object.position.z() - saucepan().table_T_object.position.z(), 0.2, 0.03);
  // Held too (the diagnostic), and the lift re-seated the pan by little.
  EXPECT_TRUE(r.held);
  EXPECT_LT(r.seat_displacement_m, 0.05);
  EXPECT_LT(r.seat_rotation_deg, 15.0);
  // Phases ran for their durations: 1 + 0.5 + 0.5 + 1 + 2 + 6 × 2 s.
  EXPECT_EQ(r.steps, 17000);
  EXPECT_NEAR(r.simulated_time_s, 17.0, 1e-9);
}

// The open hand (σ = 0 throughout) does not hold the saucepan: the same reach with the
// motor left open leaves the pan on the table.
TEST(Trial, OpenHandDoesNotHoldSaucepan) {
  TrialOptions options;
  options.close_motor = 0.0;
  options.disturbances = false;
  const TrialResult r = run_trial(softhand(), saucepan(), test::saucepan_handle_grasp(0.08, 0.0), options);
  EXPECT_TRUE(r.stable) << r.reason;
  EXPECT_FALSE(r.success_lift);
  EXPECT_FALSE(r.success_strict);
  EXPECT_GT(r.displacement_m, 0.1);  // the hand rose 0.2 m without it
  EXPECT_NE(r.reason.find("during the hold"), std::string::npos) << r.reason;
  // Not held either: over the hold the pan lies still relative to the still palm, so only
  // the rise condition tells a pan left on the table from a held one.
  EXPECT_FALSE(r.held);
  EXPECT_GT(r.seat_displacement_m, 0.1);
}

// The held diagnostic against a brute-force oracle: the same trial recorded at every step,
// the re-seat and the hold's motion recomputed from the samples (the object's centre of
// mass and orientation in the wrist frame). The saucepan gripped near the handle's root
// with the tendon capped at 2 N·m turns about 12° in the hand as the lift takes the table's
// support away, then holds still; with the rotation limit at 10° that fails success_lift
// (from the equilibrium) and is held (from the hold's start). With stop_on_failure (the
// default) the trial goes on through the hold only because held is still possible, and
// rotation_deg stays where success_lift failed.
TEST(Trial, HeldAllowsTheReSeatDuringTheLiftAndMatchesTheRecordedMotion) {
  const objects::Object& pan = saucepan();
  for (const bool stop : {true, false}) {
    TrialOptions options;
    options.disturbances = false;
    options.world.max_tendon_tension = 2.0;
    options.max_rotation_deg = 10.0;
    options.stop_on_failure = stop;
    options.rest.enabled = false;  // the whole hold (the rest rule: test_rest_rule.cpp)
    options.record_interval = options.world.time_step;
    const TrialResult r = run_trial(softhand(), pan, test::saucepan_handle_grasp(0.02), options);
    ASSERT_TRUE(r.stable) << r.reason;
    ASSERT_TRUE(r.equilibrium.valid);
    // Oracle: the samples in the wrist frame.
    auto com_in_wrist = [&](const TrialSample& s) {
      return Eigen::Vector3d(s.world_T_wrist.inverse() * (s.world_T_object * pan.centre_of_mass));
    };
    auto rot_in_wrist = [&](const TrialSample& s) { return (s.world_T_wrist.inverse() * s.world_T_object).rotation; };
    auto angle_deg = [](const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
      return 180.0 / M_PI * a.angularDistance(b);
    };
    const TrialSample* equilibrium = nullptr;
    const TrialSample* hold_start = nullptr;
    double lift_r = 0.0, hold_d = 0.0, hold_r = 0.0;
    for (const TrialSample& s : r.trajectory) {
      if (s.phase == TrialPhase::kSettle) equilibrium = &s;
      if (s.phase == TrialPhase::kLift) hold_start = &s;
      if (s.phase != TrialPhase::kHold) continue;
      ASSERT_NE(equilibrium, nullptr);
      ASSERT_NE(hold_start, nullptr);
      lift_r = std::max(lift_r, angle_deg(rot_in_wrist(s), rot_in_wrist(*equilibrium)));
      hold_d = std::max(hold_d, (com_in_wrist(s) - com_in_wrist(*hold_start)).norm());
      hold_r = std::max(hold_r, angle_deg(rot_in_wrist(s), rot_in_wrist(*hold_start)));
    }
    ASSERT_NE(hold_start, nullptr);
    EXPECT_NEAR(r.seat_displacement_m, (com_in_wrist(*hold_start) - com_in_wrist(*equilibrium)).norm(), 1e-9);
    EXPECT_NEAR(r.seat_rotation_deg, angle_deg(rot_in_wrist(*hold_start), rot_in_wrist(*equilibrium)), 1e-6);
    // Re-seated by more than the 10° allowed, then still.
    EXPECT_GT(r.seat_rotation_deg, 10.0) << "stop_on_failure " << stop;
    EXPECT_FALSE(r.success_lift);
    EXPECT_LT(hold_d, 0.05);
    EXPECT_LT(hold_r, 10.0);
    EXPECT_TRUE(r.held) << "stop_on_failure " << stop;
    // The whole hold ran (held stayed possible), and the pan rose with the hand.
    EXPECT_EQ(r.trajectory.back().phase, TrialPhase::kHold);
    EXPECT_NEAR(r.trajectory.back().t, 5.0, 1e-9);
    EXPECT_GT(r.trajectory.back().world_T_object.position.z() - equilibrium->world_T_object.position.z(), 0.1);
    if (stop) {
      // rotation_deg is the value at the step where success_lift failed: at least 10°, and
      // no more than the largest recorded (the recorded maximum goes on over the hold).
      EXPECT_GE(r.rotation_deg, 10.0);
      EXPECT_LE(r.rotation_deg, lift_r + 1e-6);
    } else {
      EXPECT_NEAR(r.rotation_deg, lift_r, 1e-6);
    }
  }
}

// The squeeze ramps in at the close phase's end: up to the close ramp's end the trial is the
// plain one's sample for sample; from the settle on the tendon pulls at its cap, where the
// plain trial's settles below it. (The power grasp of the handle pulls at the cap already at
// the default k_t = 1 N·m/rad; a softer tendon, 0.2, leaves it below.) Validation refuses a
// negative or non-finite duration.
TEST(Trial, SqueezeHoldsTheTendonAtItsCapFromTheSettleOn) {
  TrialOptions plain;
  plain.world.tendon_stiffness = 0.2;
  plain.disturbances = false;
  plain.last_phase = TrialPhase::kSettle;
  plain.record_interval = plain.world.time_step;
  TrialOptions squeezed = plain;
  squeezed.squeeze_duration = 0.25;
  const formats::Grasp grasp = test::saucepan_handle_grasp(0.02);
  const TrialResult a = run_trial(softhand(), saucepan(), grasp, plain);
  const TrialResult b = run_trial(softhand(), saucepan(), grasp, squeezed);
  ASSERT_TRUE(a.equilibrium.valid && b.equilibrium.valid) << a.reason << " / " << b.reason;
  ASSERT_EQ(b.trajectory.size(), a.trajectory.size() + 250);
  const double close_end = a.equilibrium.t - plain.settle_duration;
  std::size_t compared = 0;
  for (std::size_t k = 0; k < a.trajectory.size() && a.trajectory[k].t <= close_end + 1e-9; ++k, ++compared) {
    ASSERT_EQ(a.trajectory[k].tension, b.trajectory[k].tension) << "t = " << a.trajectory[k].t;
    ASSERT_EQ(a.trajectory[k].configuration, b.trajectory[k].configuration) << "t = " << a.trajectory[k].t;
  }
  EXPECT_GT(compared, 1000u);
  const double cap = plain.world.max_tendon_tension;
  EXPECT_LT(a.trajectory.back().tension, cap - 0.5) << "the plain grasp already pulls near the cap";
  int settle = 0;
  for (const TrialSample& s : b.trajectory)
    if (s.phase == TrialPhase::kSettle) {
      ++settle;
      EXPECT_NEAR(s.tension, cap, 1e-9) << "t = " << s.t;
    }
  EXPECT_EQ(settle, 500);
  for (const double bad : {-0.1, std::numeric_limits<double>::infinity(), std::nan("")}) {
    TrialOptions o;
    o.squeeze_duration = bad;
    EXPECT_THROW(o.validate(), std::invalid_argument) << bad;
  }
}

// Same inputs → the same verdict and trajectory, bit for bit.
TEST(Trial, Deterministic) {
  TrialOptions options;
  options.disturbances = false;
  options.hold_duration = 0.5;
  const formats::Grasp g = test::saucepan_handle_grasp(0.1);
  const TrialResult a = run_trial(softhand(), saucepan(), g, options);
  const TrialResult b = run_trial(softhand(), saucepan(), g, options);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  EXPECT_EQ(a.success_lift, b.success_lift);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.displacement_m, b.displacement_m);
  EXPECT_EQ(a.rotation_deg, b.rotation_deg);
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    const TrialSample& x = a.trajectory[i];
    const TrialSample& y = b.trajectory[i];
    ASSERT_EQ(x.t, y.t);
    ASSERT_EQ(x.configuration, y.configuration) << "sample " << i;
    ASSERT_EQ(x.world_T_object.position, y.world_T_object.position) << "sample " << i;
    ASSERT_EQ(x.world_T_object.rotation.coeffs(), y.world_T_object.rotation.coeffs()) << "sample " << i;
    ASSERT_EQ(x.world_T_wrist.position, y.world_T_wrist.position) << "sample " << i;
    ASSERT_EQ(x.tension, y.tension) << "sample " << i;
  }
  EXPECT_EQ(a.equilibrium.contacts_per_link, b.equilibrium.contacts_per_link);
}

// 100 short reaches (approach + close) from random wrist poses around the saucepan: no
// NaN anywhere, no exception; a reach that goes wrong (e.g. starts inside the pan) is a
// failed trial with a reason.
TEST(Trial, RandomReachesNeverProduceNaN) {
  Rng rng(20240611);
  TrialOptions options;
  options.close_duration = 0.15;
  options.last_phase = TrialPhase::kClose;
  options.record_interval = 0.01;
  int unstable = 0;
  for (int i = 0; i < 100; ++i) {
    Pose target(Eigen::Vector3d(rng.uniform(-0.15, 0.35), rng.uniform(-0.15, 0.15), rng.uniform(0.03, 0.3)),
                Eigen::Quaterniond(rng.normal_vector<4>()).normalized());
    Pose start = target;
    start.position += Eigen::Vector3d(rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), rng.uniform(0.0, 0.05));
    formats::Grasp g;
    g.type = "random";
    g.wrist_trajectory = {{0.0, start}, {0.15, target}};
    g.motor = {{0.0, 0.0}, {0.15, rng.uniform(0.0, 0.6)}};
    TrialResult r;
    ASSERT_NO_THROW(r = run_trial(softhand(), saucepan(), g, options)) << "trial " << i;
    if (!r.stable) {
      ++unstable;
      EXPECT_FALSE(r.reason.empty()) << "trial " << i;
      EXPECT_FALSE(r.success_lift);
    }
    for (const TrialSample& s : r.trajectory) {
      ASSERT_TRUE(finite_pose(s.world_T_object)) << "trial " << i << " t " << s.t;
      ASSERT_TRUE(finite_pose(s.world_T_wrist)) << "trial " << i << " t " << s.t;
      ASSERT_TRUE(s.configuration.allFinite()) << "trial " << i << " t " << s.t;
      ASSERT_TRUE(std::isfinite(s.tension)) << "trial " << i << " t " << s.t;
    }
  }
  EXPECT_LT(unstable, 100);  // most random reaches simply miss or touch the pan
}

// An absurd time step (50 ms) makes the grasp fail, reported with a reason, not a crash
// and not a silent success.
TEST(Trial, AbsurdTimeStepFailsWithReason) {
  TrialOptions options;
  options.world.allow_large_step = true;
  options.world.time_step = 0.05;
  options.disturbances = false;
  const TrialResult r = run_trial(softhand(), saucepan(), test::saucepan_handle_grasp(), options);
  EXPECT_FALSE(r.stable);
  EXPECT_FALSE(r.success_lift);
  EXPECT_FALSE(r.success_strict);
  EXPECT_NE(r.reason.find("unstable simulation"), std::string::npos) << r.reason;
}

TEST(Trial, JsonAndCsv) {
  TrialOptions options;
  options.last_phase = TrialPhase::kSettle;
  const TrialResult r = run_trial(softhand(), saucepan(), test::saucepan_handle_grasp(), options);
  const std::string json = trial_to_json(r, softhand(), "saucepan", "handle", 0);
  for (const char* key : {"\"success_lift\"", "\"success_strict\"", "\"displacement_m\"", "\"rotation_deg\"", "\"reason\"",
                          "\"equilibrium\"", "\"index_inner_joint\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_NE(json.find("\"displacement_m\": null"), std::string::npos);  // no hold was run
  EXPECT_NO_THROW(TrialOptions{}.validate());
  TrialOptions bad;
  bad.close_motor = 2.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace basin::sim

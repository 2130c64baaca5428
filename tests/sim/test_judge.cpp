// The randomised judge's draw: deterministic per stream, inside its ranges, uniform (moments
// against the closed forms of the uniform law), an error of execution of exactly the stated
// size, and applied to the object, the trial options and the plan without touching anything
// else. Bad ranges are refused naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "basin/objects/object.hpp"
#include "basin/sim/judge.hpp"

namespace basin::sim {
namespace {

TEST(Judge, TheSameStreamGivesTheSameDrawAndAnotherStreamAnother) {
  const JudgeRanges ranges;
  Rng a(7), b(7), c(8);
  const JudgeDraw da = draw_judge(ranges, a), db = draw_judge(ranges, b), dc = draw_judge(ranges, c);
  EXPECT_EQ(describe(da), describe(db));
  EXPECT_EQ(da.friction, db.friction);
  EXPECT_EQ(da.com_offset, db.com_offset);
  EXPECT_EQ(da.wrist.shift, db.wrist.shift);
  EXPECT_NE(da.friction, dc.friction);
}

TEST(Judge, DrawsAreUniformInsideTheirRangesAndTheErrorHasItsExactSize) {
  const JudgeRanges r;
  Rng rng(1);
  const int n = 4000;
  double f = 0, f2 = 0, m = 0, c = 0, c2 = 0, p = 0, s = 0;
  for (int i = 0; i < n; ++i) {
    const JudgeDraw d = draw_judge(r, rng);
    ASSERT_GE(d.friction, r.friction_min);
    ASSERT_LE(d.friction, r.friction_max);
    ASSERT_GE(d.mass_scale, 1 - r.mass_fraction);
    ASSERT_LE(d.mass_scale, 1 + r.mass_fraction);
    ASSERT_LE(d.com_offset.cwiseAbs().maxCoeff(), r.com_offset);
    ASSERT_GE(d.pad_rolling, 0.0);
    ASSERT_LE(d.pad_rolling, r.pad_max);
    ASSERT_GE(d.pad_spinning, 0.0);
    ASSERT_LE(d.pad_spinning, r.pad_max);
    ASSERT_NEAR(d.wrist.shift.norm(), r.wrist_error_m, 1e-15);
    ASSERT_NEAR(d.wrist.rotation.norm(), r.wrist_error_deg * M_PI / 180, 1e-15);
    f += d.friction;
    f2 += d.friction * d.friction;
    m += d.mass_scale;
    c += d.com_offset.x();
    c2 += d.com_offset.y() * d.com_offset.y();
    p += d.pad_rolling;
    s += d.pad_spinning;
  }
  // Uniform on [a, b]: mean (a + b)/2, variance (b − a)²/12; each mean within 5 standard errors.
  auto within = [&](double sum, double a, double b) {
    const double se = (b - a) / std::sqrt(12.0 * n);
    EXPECT_NEAR(sum / n, 0.5 * (a + b), 5 * se);
  };
  within(f, r.friction_min, r.friction_max);
  within(m, 1 - r.mass_fraction, 1 + r.mass_fraction);
  within(c, -r.com_offset, r.com_offset);
  within(p, 0, r.pad_max);
  within(s, 0, r.pad_max);
  const double var_f = f2 / n - (f / n) * (f / n);
  EXPECT_NEAR(var_f, std::pow(r.friction_max - r.friction_min, 2) / 12, 0.1 * std::pow(r.friction_max - r.friction_min, 2) / 12);
  EXPECT_NEAR(c2 / n, std::pow(2 * r.com_offset, 2) / 12, 0.1 * std::pow(2 * r.com_offset, 2) / 12);
}

TEST(Judge, TheDrawChangesTheObjectsMassAndCentreAndNothingElse) {
  const objects::Object mug = objects::make_object("mug_round");
  JudgeDraw d;
  d.mass_scale = 1.2;
  d.com_offset = Eigen::Vector3d(0.001, -0.002, 0.003);
  const objects::Object j = judged_object(mug, d);
  EXPECT_DOUBLE_EQ(j.mass_kg, 1.2 * mug.mass_kg);
  EXPECT_TRUE(j.inertia.isApprox(1.2 * mug.inertia, 1e-15));
  EXPECT_TRUE((j.centre_of_mass - mug.centre_of_mass - d.com_offset).norm() < 1e-15);
  EXPECT_EQ(j.name, mug.name);
  EXPECT_EQ(j.shapes.size(), mug.shapes.size());
  EXPECT_EQ(j.mesh.vertices.size(), mug.mesh.vertices.size());
  EXPECT_EQ(j.friction, mug.friction);
}

TEST(Judge, TheDrawSetsTheTrialsFrictionAndPadsAndNothingElse) {
  TrialOptions nominal;
  JudgeDraw d;
  d.friction = 0.6;
  d.pad_rolling = 0.001;
  d.pad_spinning = 0.005;
  const TrialOptions j = judged_options(nominal, d);
  EXPECT_EQ(j.world.friction, 0.6);
  EXPECT_EQ(j.world.pad_rolling_friction, 0.001);
  EXPECT_EQ(j.world.pad_spinning_friction, 0.005);
  TrialOptions back = j;
  back.world.friction = nominal.world.friction;
  back.world.pad_rolling_friction = nominal.world.pad_rolling_friction;
  back.world.pad_spinning_friction = nominal.world.pad_spinning_friction;
  EXPECT_EQ(back.world.time_step, nominal.world.time_step);
  EXPECT_EQ(back.world.max_tendon_tension, nominal.world.max_tendon_tension);
  EXPECT_EQ(back.lift_height, nominal.lift_height);
  EXPECT_EQ(back.max_rotation_deg, nominal.max_rotation_deg);
  EXPECT_NO_THROW(j.validate());
}

TEST(Judge, TheErrorMovesTheFinalWristByItsSize) {
  formats::Grasp g;
  g.type = "rim";
  g.wrist_trajectory = {{0.0, Pose(Eigen::Vector3d(0.3, 0, 0.2), Eigen::Quaterniond::Identity())},
                        {1.0, Pose(Eigen::Vector3d(0.1, 0, 0.1), Eigen::Quaterniond::Identity())}};
  g.motor = {{0.0, 0.0}, {1.0, 1.0}};
  Rng rng(3);
  const JudgeDraw d = draw_judge(JudgeRanges{}, rng);
  const formats::Grasp j = judged_grasp(g, d);
  const Pose& before = g.wrist_trajectory.back().world_T_wrist;
  const Pose& after = j.wrist_trajectory.back().world_T_wrist;
  EXPECT_NEAR((after.position - before.position).norm(), 0.002, 1e-12);
  EXPECT_NEAR(after.rotation.angularDistance(before.rotation), M_PI / 180, 1e-9);
  EXPECT_EQ(j.motor.size(), g.motor.size());
}

TEST(Judge, BadRangesAreRefusedNamingTheField) {
  auto refused = [](JudgeRanges r, const std::string& field) {
    Rng rng(1);
    try {
      draw_judge(r, rng);
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  JudgeRanges r;
  r.friction_min = 0;
  refused(r, "friction_min");
  r = {};
  r.friction_max = 0.4;
  refused(r, "friction_max");
  r = {};
  r.mass_fraction = 1.0;
  refused(r, "mass_fraction");
  r = {};
  r.com_offset = nan;
  refused(r, "com_offset");
  r = {};
  r.pad_max = -0.001;
  refused(r, "pad_max");
  r = {};
  r.wrist_error_deg = std::numeric_limits<double>::infinity();
  refused(r, "wrist_error_deg");
}

}  // namespace
}  // namespace basin::sim

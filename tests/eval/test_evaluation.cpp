// The experiment layer: success intervals, placements, ablations, the random baseline.
#include <gtest/gtest.h>

#include <cmath>

#include "basin/core/rng.hpp"
#include "basin/eval/evaluation.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/learn/learner.hpp"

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
            "success_lift,success_strict,displacement_m,rotation_deg,reason,infer_s,trial_s");
  EXPECT_NE(csv.find("\"moved 0.2 m, then \"\"dropped\"\"\""), std::string::npos);
}

}  // namespace
}  // namespace basin::eval

namespace basin::eval {
namespace {

// Issue check: a training grasp transferred back to its own training object scores near the
// top and succeeds in simulation. The saucepan (handle grasps' training object), one default
// view, 3 000 seeds per type: the best grasp must be a handle grasp and it must hold.
TEST(Transfer, TheSaucepanGetsAHandleGraspThatHolds) {
  const hand::HandModel hand = hand::HandModel::softhand();
  const learn::GraspModels models = learn::learn_models(std::string(BASIN_DATA_DIR) + "/demos", hand);
  EvaluationOptions o;
  o.infer.seeds = 3000;
  o.trial.disturbances = false;
  o.seed = 1;
  const TrialRecord r = run_placement(models, hand, objects::make_object("saucepan"), 0, o);
  EXPECT_EQ(r.grasp_type, "handle");
  EXPECT_TRUE(r.success_lift) << r.reason;
}

}  // namespace
}  // namespace basin::eval

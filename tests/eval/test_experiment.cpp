// The experiment's driver: placements, the random baseline, the ablations, a transferred
// grasp, the error of execution, concurrent placements.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "basin/core/rng.hpp"
#include "basin/eval/baselines.hpp"
#include "basin/eval/experiment.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/learn/learner.hpp"
#include "experiment_fixtures.hpp"

namespace basin::eval {
namespace {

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
    const formats::Grasp g = random_grasp(hand, cloud, rng);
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

// The error of execution: the executed plan is the planned one moved by exactly the error's
// size; sensing and planning do not change; the seed picks another draw; none is the default.
TEST(Evaluate, WristErrorMovesTheExecutedPlanOnly) {
  const hand::HandModel hand = hand::HandModel::softhand();
  const std::vector<objects::Object> objs{objects::make_object("coffee_tin")};
  auto run = [&](double metres, double radians, std::uint64_t seed, std::vector<formats::Grasp>* executed) {
    EvaluationOptions o = random_lift_options(3);
    o.placements = 1;
    o.wrist_error_m = metres;
    o.wrist_error_rad = radians;
    o.wrist_error_seed = seed;
    return evaluate(learn::GraspModels{}, hand, objs, o, {},
                    [&](const TrialRecord&, const TrialDetail& d) { executed->push_back(d.grasp); });
  };
  std::vector<formats::Grasp> plain, none, moved, moved_again, other;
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

// Placements run concurrently (EvaluationOptions::jobs) give the same records, in the same
// order, as one at a time; only the wall times differ. The observer is called in order from
// the calling thread, and an observer's exception stops the run and comes out of evaluate.
TEST(Evaluate, ConcurrentPlacementsGiveTheSameRecordsInOrder) {
  const hand::HandModel hand = hand::HandModel::softhand();
  EvaluationOptions o = random_lift_options(3);
  const std::vector<objects::Object> objs = {objects::make_object("coffee_tin"), objects::make_object("cup")};
  auto without_times = [](std::vector<TrialRecord> records) {
    for (TrialRecord& r : records) r.infer_s = r.trial_s = r.verify_s = r.judge_s = 0.0;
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

// The shipped demonstration set (data/demos): its contents, and that every example's grasp
// holds when re-run with the full lift protocol (its file format: tests/formats).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "basin/cloud/mesh.hpp"
#include "basin/formats/demo_set.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/teacher.hpp"
#include "basin/sim/trial.hpp"

namespace basin::sim {
namespace {

const std::string kDemoDir = std::string(BASIN_DATA_DIR) + "/demos";

const formats::DemoSet& shipped() {
  static const formats::DemoSet set = formats::load_demo_set(kDemoDir + "/demos.json");
  return set;
}

const hand::HandModel& softhand() {
  static const hand::HandModel model = hand::HandModel::softhand();
  return model;
}

TEST(DemoSet, ShippedSetIsComplete) {
  const formats::DemoSet& set = shipped();
  EXPECT_EQ(set.format_version, formats::kDemoSetFormatVersion);
  EXPECT_EQ(set.hand, softhand().name());
  ASSERT_EQ(static_cast<int>(set.joint_names.size()), softhand().num_dofs());
  for (int k = 0; k < softhand().num_dofs(); ++k) EXPECT_EQ(set.joint_names[static_cast<std::size_t>(k)], softhand().dof_name(k));
  for (const char* type : {"rim", "pinch", "handle"}) {
    const auto examples = set.of_type(type);
    ASSERT_EQ(examples.size(), 3u) << type;
    for (const formats::DemoExample* e : examples) {
      EXPECT_EQ(e->object, std::string(type) == "handle" ? "saucepan" : "colander");
      EXPECT_GE(e->bundle.size(), 1u) << type << " " << e->index;
      EXPECT_FALSE(e->contacts.empty()) << type << " " << e->index;
      softhand().check_configuration(e->configuration, 1e-3);
      // object_T_wrist is consistent with the two world poses.
      const Pose expect = e->world_T_object.inverse() * e->world_T_wrist;
      EXPECT_LT((expect.position - e->object_T_wrist.position).norm(), 1e-4);
      for (const formats::DemoTrajectory& t : e->bundle) {
        ASSERT_GE(t.size(), 2u);
        EXPECT_EQ(t.t.front(), 0.0);
        // Every trajectory ends at the example's final wrist pose (relative pose = identity)
        // and at an equilibrium close to the example's.
        EXPECT_LT(t.final_T_wrist.back().position.norm(), 1e-4);
        EXPECT_LT((t.world_T_wrist.back().position - e->world_T_wrist.position).norm(), 1e-4);
        EXPECT_LE((t.configuration.back() - e->configuration).cwiseAbs().maxCoeff(),
                  TeacherOptions{}.max_configuration_difference + 1e-3);
        EXPECT_NEAR(t.motor.back(), 1.0, 1e-3);
      }
    }
  }
}

TEST(DemoSet, CloudsLoad) {
  const formats::DemoSet& set = shipped();
  for (const char* object : {"colander", "saucepan"}) {
    const formats::DemoCloud* c = set.cloud_of(object);
    ASSERT_NE(c, nullptr) << object;
    ASSERT_FALSE(c->files.empty());
    for (const std::string& f : c->files) {
      const cloud::PointCloud cloud = cloud::load_cloud(kDemoDir + "/" + f, 1000);
      // Points lie on the object at rest (within its bounds, grown by the noise).
      const objects::Object o = objects::make_object(object);
      for (const Eigen::Vector3d& p : cloud.points) {
        ASSERT_TRUE((p.array() >= o.bounds_min.array() - 0.01).all() && (p.array() <= o.bounds_max.array() + 0.01).all())
            << f << ": " << p.transpose();
      }
    }
  }
}

// Every example's grasp holds: its first (nominal) reach, replayed as a plan with the full
// 2 s hold of the trial protocol, passes the lift test — under the contact model the set was
// made with, which its generator line records (rigid point contacts at μ 0.5; the trials'
// default is the soft pads at μ 1.0, under which rim 0 and 2 turn > 15°), on
// the walls it was made on (3 cm boxes, wider than the catalogue's default; a generator line
// without --wall-box-width means them).
TEST(DemoSet, EveryExampleHolds) {
  const formats::DemoSet& set = shipped();
  ASSERT_NE(set.generator.find("--pad-rolling 0 --pad-spinning 0 --friction 0.5"), std::string::npos) << set.generator;
  for (const formats::DemoExample& e : set.examples) {
    ASSERT_FALSE(e.bundle.empty());
    const formats::DemoTrajectory& t = e.bundle.front();
    formats::Grasp g;
    g.type = e.type;
    for (std::size_t i = 0; i < t.size(); ++i) {
      g.wrist_trajectory.push_back({t.t[i], t.world_T_wrist[i]});
      g.motor.push_back({t.t[i], std::min(1.0, std::max(0.0, t.motor[i]))});
    }
    TrialOptions options;
    options.disturbances = false;
    options.record_interval = 0.0;
    options.world.friction = 0.5;
    options.world.pad_rolling_friction = 0.0;
    options.world.pad_spinning_friction = 0.0;
    objects::CatalogueOptions walls;
    walls.wall_box_width = 0.03;
    ASSERT_EQ(set.generator.find("--wall-box-width"), std::string::npos) << set.generator;
    const TrialResult r = run_trial(softhand(), objects::make_object(e.object, walls), g, options);
    EXPECT_TRUE(r.success_lift) << e.type << " " << e.index << ": " << r.reason;
  }
}

}  // namespace
}  // namespace basin::sim

namespace basin::sim {
namespace {

// The teacher is deterministic: one example with a tiny bundle, twice, same seed → the
// same JSON, bit for bit.
TEST(Teacher, SameSeedSameExample) {
  TeacherOptions options;
  options.trajectories = 2;
  options.max_tries = 1;
  options.trial.hold_duration = 0.3;
  const TeacherTarget target = teacher_targets()[6];  // handle 0
  const objects::Object pan = objects::make_object(target.object);
  formats::DemoSet a, b;
  a.hand = b.hand = "x";
  a.joint_names = b.joint_names = {"q"};
  Rng r1(7), r2(7);
  a.examples.push_back(demonstrate_example(softhand(), pan, target, options, r1));
  b.examples.push_back(demonstrate_example(softhand(), pan, target, options, r2));
  EXPECT_EQ(a.examples[0].tried, 2);
  EXPECT_FALSE(a.examples[0].bundle.empty());
  EXPECT_EQ(formats::demo_set_to_json(a), formats::demo_set_to_json(b));
}

// object_motion_m against analytic motions of the object's own mesh: none, a translation
// (every vertex moves by it), and a turn by θ about the object's z axis through its origin
// (a vertex at distance r from the axis moves 2 r sin(θ/2); the largest r wins).
TEST(Teacher, ObjectMotionIsTheLargestVertexDisplacement) {
  const objects::Object can = objects::make_object("can");
  const Pose rest = can.table_T_object;
  EXPECT_EQ(object_motion_m(can, rest, rest), 0.0);
  const Eigen::Vector3d t(0.01, -0.02, 0.005);
  EXPECT_NEAR(object_motion_m(can, rest, Pose(rest.position + t, rest.rotation)), t.norm(), 1e-12);
  double r_max = 0.0;
  for (const Eigen::Vector3d& v : can.mesh.vertices) r_max = std::max(r_max, std::hypot(v.x(), v.y()));
  ASSERT_GT(r_max, 0.02);
  const double theta = 0.3;
  const Pose turned = rest * Pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ())));
  EXPECT_NEAR(object_motion_m(can, rest, turned), 2.0 * r_max * std::sin(theta / 2.0), 1e-9);
}

// Re-aiming (TeacherOptions::re_aims): handle 0 under the shipped set's contact model. Its
// nominal reach drags the saucepan several centimetres while the hand closes; one re-aim
// moves the target to the equilibrium relation that reach produced (the wrist where it ended
// relative to the pan, the pan at rest) and is taken only if it holds and the pan moves less.
// Checked: the example's target is that relation exactly, it moves the pan less than the
// nominal reach did, and re_aims = 0 is the example without it.
TEST(Teacher, ReAimingArrivesWhereTheGraspEndedAndMovesTheObjectLess) {
  TeacherOptions options;
  options.trajectories = 1;
  options.max_tries = 0;
  options.trial.world.friction = 0.5;
  options.trial.world.pad_rolling_friction = 0.0;
  options.trial.world.pad_spinning_friction = 0.0;
  const TeacherTarget target = teacher_targets()[6];  // handle 0
  const objects::Object pan = objects::make_object(target.object);
  Rng r0(3), r1(3);
  const formats::DemoExample plain = demonstrate_example(softhand(), pan, target, options, r0);
  options.re_aims = 1;
  const formats::DemoExample aimed = demonstrate_example(softhand(), pan, target, options, r1);
  ASSERT_FALSE(plain.bundle.empty());
  ASSERT_FALSE(aimed.bundle.empty());
  EXPECT_EQ(aimed.tried, plain.tried + 1);
  const double moved_plain = object_motion_m(pan, pan.table_T_object, plain.world_T_object);
  const double moved_aimed = object_motion_m(pan, pan.table_T_object, aimed.world_T_object);
  EXPECT_GT(moved_plain, 0.02);  // the premise: the nominal reach drags the pan
  EXPECT_LT(moved_aimed, 0.5 * moved_plain) << moved_plain << " -> " << moved_aimed;
  // The re-aimed reach ends (the kinematic wrist's arrival) at the plain example's relation.
  const Pose expected = pan.table_T_object * plain.object_T_wrist;
  EXPECT_LT((aimed.world_T_wrist.position - expected.position).norm(), 1e-7);
  EXPECT_GT(std::abs(aimed.world_T_wrist.rotation.dot(expected.rotation)), 1.0 - 1e-10);
  TeacherOptions bad;
  bad.re_aims = -1;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace basin::sim


namespace basin::sim {
namespace {

// The paper's distinction (Sec. V): in the pinch grasp the thumb goes inside the rim, in the
// rim grasp the fingers do. Every shipped colander example's equilibrium satisfies it: the
// configuration posed at object_T_wrist puts each distal link's pad on its type's side of
// the wall (radius from the colander's axis < 0.1035 m inside, > 0.1065 m outside).
TEST(DemoSet, DistalLinksOnTheirSideOfTheRim) {
  int checked = 0;
  for (const formats::DemoExample& e : shipped().examples) {
    if (e.type != "pinch" && e.type != "rim") continue;
    ASSERT_EQ(e.object, "colander");
    const RimSides sides = rim_sides(softhand(), e.object_T_wrist, e.configuration);
    std::string why;
    EXPECT_TRUE(rim_sides_ok(e.type, sides, &why)) << e.type << " " << e.index << ": " << why;
    ASSERT_EQ(sides.finger_radius.size(), 4u);
    if (e.type == "pinch") {
      EXPECT_LT(sides.thumb_radius, kColanderRimInnerRadius) << e.index;
      for (double r : sides.finger_radius) EXPECT_GT(r, kColanderRimOuterRadius) << e.index;
    } else {
      EXPECT_GT(sides.thumb_radius, kColanderRimOuterRadius) << e.index;
      for (double r : sides.finger_radius) EXPECT_LT(r, kColanderRimInnerRadius) << e.index;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

// rim_sides against an independent path: the distal link pose from wrist_T_link (the single
// chain walk) composed with the shape's URDF origin, for a hand translated and turned about
// the object's axis (which must not change the radius).
TEST(Teacher, RimSidesMatchesTheChainWalk) {
  const hand::HandModel& hand = softhand();
  Eigen::VectorXd q = 0.5 * (hand.lower_limits() + hand.upper_limits());
  const Pose object_T_wrist(Eigen::Vector3d(0.03, -0.02, 0.1), Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized())));
  const Pose turn(Eigen::Vector3d::Zero(), Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Eigen::Vector3d::UnitZ())));
  const RimSides a = rim_sides(hand, object_T_wrist, q), b = rim_sides(hand, turn * object_T_wrist, q);
  auto expect = [&](const char* name) {
    const int l = hand.link_index(name);
    const Pose p = object_T_wrist * wrist_T_link(hand, l, q) * hand.link(l).shapes.at(0).link_T_shape;
    return std::hypot(p.position.x(), p.position.y());
  };
  EXPECT_NEAR(a.thumb_radius, expect("thumb_distal"), 1e-9);
  EXPECT_NEAR(b.thumb_radius, a.thumb_radius, 1e-9);
  const char* fingers[4] = {"index_distal", "middle_distal", "ring_distal", "little_distal"};
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(a.finger_radius[static_cast<std::size_t>(k)], expect(fingers[k]), 1e-9) << fingers[k];
    EXPECT_NEAR(b.finger_radius[static_cast<std::size_t>(k)], a.finger_radius[static_cast<std::size_t>(k)], 1e-9);
  }
  EXPECT_THROW(rim_sides(hand, object_T_wrist, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(Teacher, RimSidesRule) {
  RimSides pinch{0.09, {0.12, 0.12, 0.125, 0.13}}, rim{0.12, {0.08, 0.09, 0.09, 0.095}};
  std::string why;
  EXPECT_TRUE(rim_sides_ok("pinch", pinch));
  EXPECT_FALSE(rim_sides_ok("rim", pinch, &why));
  EXPECT_NE(why.find("thumb_distal"), std::string::npos) << why;
  EXPECT_TRUE(rim_sides_ok("rim", rim));
  EXPECT_FALSE(rim_sides_ok("pinch", rim));
  EXPECT_TRUE(rim_sides_ok("handle", rim));
  // On the wall itself (between the inner and outer radius) is neither side.
  RimSides on = pinch;
  on.finger_radius[2] = 0.105;
  EXPECT_FALSE(rim_sides_ok("pinch", on, &why));
  EXPECT_NE(why.find("ring_distal"), std::string::npos) << why;
  on = rim;
  on.thumb_radius = 0.105;
  EXPECT_FALSE(rim_sides_ok("rim", on));
}

}  // namespace
}  // namespace basin::sim

// The shipped SoftHand description: structure, names, limits, synergy numbers, mass data.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <Eigen/Eigenvalues>

#include "basin/hand/hand_model.hpp"
#include "hand_test_util.hpp"

namespace basin::hand {
namespace {

using test::softhand;

TEST(HandModel, SoftHandHasNineteenCoordinatesAndATree) {
  const HandModel& m = softhand();
  EXPECT_EQ(m.num_dofs(), 19);
  EXPECT_EQ(m.num_joints(), 34);  // 1 fixed (wrist->palm) + 19 actuated + 14 mimic halves
  EXPECT_EQ(m.num_links(), 35);
  EXPECT_EQ(m.link(0).name, "wrist");
  EXPECT_EQ(m.link(m.wrist_link()).name, "wrist");
  EXPECT_EQ(m.link(m.palm_link()).name, "palm");
  // topological order: link i's parent joint is i − 1, its parent link comes before it
  for (int i = 1; i < m.num_links(); ++i) {
    EXPECT_EQ(m.link(i).parent_joint, i - 1);
    EXPECT_EQ(m.joint(i - 1).child_link, i);
    EXPECT_LT(m.joint(i - 1).parent_link, i);
  }
  EXPECT_EQ(m.chain(m.link_index("index_distal")).size(), 8u);  // palm, abd, 3 × (hinge + mimic)
}

TEST(HandModel, CoordinatesFollowTheSynergyFile) {
  const HandModel& m = softhand();
  const char* names[] = {
      "thumb_abd_joint",    "thumb_inner_joint",   "thumb_outer_joint",  "index_abd_joint",
      "index_inner_joint",  "index_middle_joint",  "index_outer_joint",  "middle_abd_joint",
      "middle_inner_joint", "middle_middle_joint", "middle_outer_joint", "ring_abd_joint",
      "ring_inner_joint",   "ring_middle_joint",   "ring_outer_joint",   "little_abd_joint",
      "little_inner_joint", "little_middle_joint", "little_outer_joint"};
  for (int k = 0; k < 19; ++k) {
    EXPECT_EQ(m.dof_name(k), names[k]);
    EXPECT_EQ(m.find_dof(names[k]), k);
  }
  // every rolling joint's second half follows the first with multiplier 1
  int mimics = 0;
  for (const Joint& j : m.joints()) {
    if (!j.is_mimic) continue;
    ++mimics;
    EXPECT_EQ(j.name, m.dof_name(j.dof) + "_mimic");
    EXPECT_EQ(j.multiplier, 1.0);
    EXPECT_EQ(j.offset, 0.0);
    EXPECT_DOUBLE_EQ(j.parent_T_joint.position.x(), 0.013);  // 13 mm between the two hinges
  }
  EXPECT_EQ(mimics, 14);
}

TEST(HandModel, LimitsAndSynergyNumbersMatchTheSource) {
  const HandModel& m = softhand();
  const double quarter = 0.785398163;
  EXPECT_DOUBLE_EQ(m.lower_limits()[0], 0.0);
  EXPECT_DOUBLE_EQ(m.upper_limits()[0], 1.570796327);
  for (const char* abd :
       {"index_abd_joint", "middle_abd_joint", "ring_abd_joint", "little_abd_joint"}) {
    EXPECT_DOUBLE_EQ(m.lower_limits()[m.find_dof(abd)], -0.523598776);
    EXPECT_DOUBLE_EQ(m.upper_limits()[m.find_dof(abd)], 0.523598776);
  }
  for (int k = 0; k < 19; ++k) {
    if (m.dof_name(k).find("abd") != std::string::npos) continue;
    EXPECT_DOUBLE_EQ(m.lower_limits()[k], 0.0) << m.dof_name(k);
    EXPECT_DOUBLE_EQ(m.upper_limits()[k], quarter) << m.dof_name(k);
  }
  const Synergy& s = m.synergy();
  EXPECT_DOUBLE_EQ(s.actuator_reduction, 4.5);
  EXPECT_DOUBLE_EQ(s.transmission[0], 1.3);
  EXPECT_DOUBLE_EQ(s.transmission[m.find_dof("index_abd_joint")], -0.2);
  EXPECT_DOUBLE_EQ(s.transmission[m.find_dof("middle_abd_joint")], 0.0);
  EXPECT_DOUBLE_EQ(s.transmission[m.find_dof("ring_abd_joint")], 0.2);
  EXPECT_DOUBLE_EQ(s.transmission[m.find_dof("little_abd_joint")], 0.4);
  EXPECT_TRUE((s.stiffness.array() == 1.0).all());
  EXPECT_EQ(s.closed_dofs.size(), 14u);
  EXPECT_NEAR(s.closing_multiplier, quarter, 1e-12);  // K u / R for every flexion half-angle
}

TEST(HandModel, ContactLinksArePalmAndPhalanges) {
  const HandModel& m = softhand();
  std::set<std::string> names;
  for (int l : m.contact_links()) {
    names.insert(m.link(l).name);
    EXPECT_FALSE(m.link(l).shapes.empty());
  }
  EXPECT_EQ(names.size(), 16u);
  for (const char* n :
       {"palm", "thumb_knuckle", "thumb_proximal", "thumb_distal", "index_proximal", "index_middle",
        "index_distal", "middle_distal", "ring_middle", "little_proximal"})
    EXPECT_TRUE(names.count(n)) << n;
  EXPECT_FALSE(names.count("index_knuckle"));
  EXPECT_FALSE(names.count("index_inner_roll"));
}

TEST(HandModel, MassesAndInertiaAreUsableByASimulator) {
  const HandModel& m = softhand();
  double total = 0.0;
  for (const Link& l : m.links()) {
    if (l.name == "wrist") {
      EXPECT_FALSE(l.has_inertial);
      continue;
    }
    ASSERT_TRUE(l.has_inertial) << l.name;
    EXPECT_GT(l.inertial.mass, 0.0) << l.name;
    total += l.inertial.mass;
    // a physical inertia tensor: symmetric, positive definite, triangle inequality
    const Eigen::Matrix3d& I = l.inertial.inertia;
    EXPECT_TRUE(I.isApprox(I.transpose()));
    const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
    EXPECT_GT(e.minCoeff(), 0.0) << l.name;
    EXPECT_LE(e.maxCoeff(), e.sum() - e.maxCoeff() + 1e-15) << l.name;
    if (!l.shapes.empty()) {  // box inertia of the link's own box and mass
      const Eigen::Matrix3d box = l.shapes[0].solid_inertia(l.inertial.mass);
      EXPECT_TRUE(I.isApprox(box, 1e-4)) << l.name;
    }
  }
  EXPECT_NEAR(total, 0.228 + 0.024 + 4 * 0.029 + 14 * 0.001, 1e-9);  // ≈ 0.38 kg
  // palm box = bounding box of the palm's collision mesh
  const Shape& palm = m.link(m.palm_link()).shapes.at(0);
  EXPECT_EQ(palm.type, ShapeType::kBox);
  EXPECT_NEAR(2 * palm.half_extents.z(), 0.124869, 1e-9);
  EXPECT_NEAR(palm.link_T_shape.position.z() - palm.half_extents.z(), -0.0115, 1e-9);
}

TEST(HandModel, LookupByName) {
  const HandModel& m = softhand();
  EXPECT_EQ(m.find_link("no_such_link"), -1);
  EXPECT_EQ(m.find_joint("no_such_joint"), -1);
  EXPECT_THROW(m.link_index("no_such_link"), std::invalid_argument);
  try {
    m.joint_index("no_such_joint");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_joint"), std::string::npos);
  }
}

}  // namespace
}  // namespace basin::hand

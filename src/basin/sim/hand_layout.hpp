// basin/sim/hand_layout.hpp — how a HandModel becomes simulator bodies and hinges.
//
// Internal to the simulator (world_hand.cpp builds the hand from it) but free of ODE, so tests
// can inspect it. See world.hpp for the rules: the wrist and its fixed children form body 0; every other body
// hangs from its parent body by one hinge per synergy coordinate; a rolling joint (hinge,
// frameless roll link, mimic hinge of the same coordinate) becomes one hinge at d/2 with
// gain 2.
//
// Body frames are the frames of their main link (body_T_link is the identity for it).
// For body b with parent p at configuration q:
//     p_T_b(q) = parent_T_hinge · Rot(axis, gain·q[dof]) · hinge_T_body.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/core/pose.hpp"
#include "basin/hand/hand_model.hpp"

namespace basin::sim {

struct BodySpec {
  std::string name;              ///< name of the main link
  int main_link = -1;
  std::vector<int> links;        ///< links whose geometry this body carries (main link first)
  int parent_body = -1;          ///< −1 for body 0
  int dof = -1;                  ///< coordinate of the hinge
  double gain = 1.0;             ///< hinge angle = gain·q[dof]
  Pose parent_T_hinge;           ///< hinge frame in the parent body's frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, hinge frame
  Pose hinge_T_body;
  double lower = 0.0, upper = 0.0;  ///< hinge angle limits (gain × coordinate limits)
  double mass = 0.0;                ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< body frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the com, body axes
};

/// A frameless link inside a rolling joint: its pose is that of the first half-hinge.
struct RollLink {
  int link = -1;
  int parent_body = -1;
  Pose parent_T_joint;  ///< the first half-hinge's frame in the parent body
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  int dof = -1;
};

struct HandLayout {
  std::vector<BodySpec> bodies;
  std::vector<int> link_body;       ///< body of each link, −1 for roll links
  std::vector<Pose> body_T_link;    ///< link frame in its body (roll links: unused)
  std::vector<RollLink> roll_links;
  std::vector<int> dof_body;        ///< body whose hinge drives each coordinate
  Eigen::VectorXd reference_q;      ///< clamp(0): the configuration at which hinges are created

  /// Throws std::invalid_argument naming the joint for an unsupported hand.
  static HandLayout build(const hand::HandModel& hand);

  /// world_T_body for every body at wrist pose and configuration q (no checks).
  std::vector<Pose> body_poses(const Pose& world_T_wrist, const Eigen::VectorXd& q) const;
  /// world_T_link for every link from the bodies' poses (roll links from q).
  std::vector<Pose> link_poses(const std::vector<Pose>& world_T_body, const Eigen::VectorXd& q) const;
};

}  // namespace basin::sim

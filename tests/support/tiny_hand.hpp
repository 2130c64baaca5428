// tests/support/tiny_hand.hpp — a one-link "hand" shared by tests whose oracles need
// kinematics that can be written out by hand (header only).
//
// A wrist (no geometry) and a fingertip box 20 × 16 × 30 mm (half extents 10, 8, 15 mm)
// centred on its own frame, on a hinge about x whose origin is 5 cm along the wrist's z axis:
// wrist_T_tip(q) = (0, 0, 0.05) · Rot(x, q), q ∈ [−1, 1].
#pragma once

#include "basin/hand/hand_model.hpp"

namespace basin::testing {

inline const char* kTinyUrdf = R"(<?xml version="1.0"?>
<robot name="tiny_hand">
  <link name="wrist"/>
  <link name="tip">
    <inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.02 0.016 0.03"/></geometry></collision>
  </link>
  <joint name="tip_joint" type="revolute">
    <parent link="wrist"/><child link="tip"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>)";

inline const char* kTinySynergy = R"({"format_version": 1, "wrist_link": "wrist", "actuator_reduction": 1.0,
  "joints": [{"name": "tip_joint", "transmission": 1.0, "stiffness": 1.0}],
  "contact_links": ["tip"]})";

inline hand::HandModel tiny_hand() { return hand::HandModel::from_strings(kTinyUrdf, kTinySynergy); }

}  // namespace basin::testing

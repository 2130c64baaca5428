// The hand of a Simulation: its bodies, geoms, hinges and dampers (world.hpp, "The hand as
// rigid bodies"), and the actuation that drives them. See world_impl.h.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include <ode/ode.h>

#include "basin/hand/synergy.hpp"
#include "basin/sim/world_impl.h"

namespace basin::sim {

using detail::set_body_pose;
using detail::set_geom_offset;

// An actuation input (the motor σ or the squeeze s): a non-finite value is 0, the rest is
// clamped into [0, 1]; the tendon command follows a change.
void Simulation::Impl::set_actuation(double& input, double value) {
  if (!std::isfinite(value)) value = 0.0;
  value = std::clamp(value, 0.0, 1.0);
  if (value == input) return;
  input = value;
  set_tendon_command();
}

void Simulation::Impl::set_tendon_command() {
  const hand::Synergy& syn = hand->synergy();
  const Eigen::VectorXd q_free = hand::free_space_closing(*hand, motor);
  tendon_command = motor * syn.closing_multiplier / options.tendon_stiffness + hand::tendon_displacement(*hand, q_free) +
                   squeeze * std::max(0.0, options.max_tendon_tension - syn.closing_multiplier) / options.tendon_stiffness;
}

double Simulation::Impl::hinge_angle(int b) const { return dJointGetHingeAngle(hinges[static_cast<std::size_t>(b)]) + angle_offset[static_cast<std::size_t>(b)]; }

Eigen::VectorXd Simulation::Impl::configuration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(hand->num_dofs());
  for (int b = 1; b < static_cast<int>(bodies.size()); ++b) {
    const BodySpec& s = layout.bodies[static_cast<std::size_t>(b)];
    q[s.dof] = hinge_angle(b) / s.gain;
  }
  return q;
}

// Bodies are created at the reference configuration (ODE's hinge angle zero), each with its
// geoms, then its hinge and damper; then all are moved to q0.
void Simulation::Impl::build_hand(const Pose& world_T_wrist, const Eigen::VectorXd& q0) {
  const int nb = static_cast<int>(layout.bodies.size());
  bodies.assign(static_cast<std::size_t>(nb), nullptr);
  hinges.assign(static_cast<std::size_t>(nb), nullptr);
  dampers.assign(static_cast<std::size_t>(nb), nullptr);
  angle_offset.assign(static_cast<std::size_t>(nb), 0.0);
  const Eigen::VectorXd q_ref = layout.reference_q;
  const std::vector<Pose> ref = layout.body_poses(world_T_wrist, q_ref);
  for (int b = 0; b < nb; ++b) {
    dBodyID body = create_hand_body(b, ref);
    add_hand_geoms(b, body);
    if (b == 0) continue;
    join_hand_body(b, ref, q_ref);
  }
  place_hand(world_T_wrist, q0);
}

dBodyID Simulation::Impl::create_hand_body(int b, const std::vector<Pose>& ref) {
  const BodySpec& s = layout.bodies[static_cast<std::size_t>(b)];
  dBodyID body = dBodyCreate(world);
  bodies[static_cast<std::size_t>(b)] = body;
  dMass m;
  dMassSetZero(&m);
  if (b == 0) {
    dMassSetSphereTotal(&m, 1.0, 0.05);
  } else {
    dMassSetParameters(&m, s.mass, 0, 0, 0, s.inertia(0, 0), s.inertia(1, 1), s.inertia(2, 2), s.inertia(0, 1),
                       s.inertia(0, 2), s.inertia(1, 2));
  }
  dBodySetMass(body, &m);
  const Pose world_T_com = ref[static_cast<std::size_t>(b)] * Pose(s.com, Eigen::Quaterniond::Identity());
  set_body_pose(body, world_T_com.position, world_T_com.rotation);
  if (b == 0) dBodySetKinematic(body);
  dBodySetAutoDisableFlag(body, 0);
  dBodySetGyroscopicMode(body, 1);
  return body;
}

void Simulation::Impl::add_hand_geoms(int b, dBodyID body) {
  const BodySpec& s = layout.bodies[static_cast<std::size_t>(b)];
  for (int l : s.links) {
    const hand::Link& link = hand->link(l);
    const Pose body_T_link = layout.body_T_link[static_cast<std::size_t>(l)];
    for (const hand::Shape& shape : link.shapes) {
      dGeomID g = nullptr;
      switch (shape.type) {
        case hand::ShapeType::kBox:
          g = dCreateBox(hand_space, 2 * shape.half_extents.x(), 2 * shape.half_extents.y(), 2 * shape.half_extents.z());
          break;
        case hand::ShapeType::kSphere: g = dCreateSphere(hand_space, shape.radius); break;
        case hand::ShapeType::kCylinder: g = dCreateCylinder(hand_space, shape.radius, 2 * shape.half_length); break;
      }
      dGeomSetBody(g, body);
      set_geom_offset(g, Pose(-s.com, Eigen::Quaterniond::Identity()) * body_T_link * shape.link_T_shape);
      dGeomSetData(g, tag(GeomKind::kHand, l));
    }
  }
}

dBodyID Simulation::Impl::create_chain_base() {
  dBodyID base = dBodyCreate(world);
  dMass pm;
  dMassSetSphereTotal(&pm, 1.0, 0.05);
  dBodySetMass(base, &pm);
  const dReal* p0 = dBodyGetPosition(bodies[0]);
  dBodySetPosition(base, p0[0], p0[1], p0[2]);
  dBodySetQuaternion(base, dBodyGetQuaternion(bodies[0]));
  dBodySetKinematic(base);
  dBodySetAutoDisableFlag(base, 0);
  dBodySetGyroscopicMode(base, 1);
  chain_bases.push_back(base);
  return base;
}

// The parent of a chain's first body is the chain's own kinematic twin of body 0.
void Simulation::Impl::join_hand_body(int b, const std::vector<Pose>& ref, const Eigen::VectorXd& q_ref) {
  const BodySpec& s = layout.bodies[static_cast<std::size_t>(b)];
  dBodyID body = bodies[static_cast<std::size_t>(b)];
  dBodyID parent = bodies[static_cast<std::size_t>(s.parent_body)];
  if (s.parent_body == 0) parent = create_chain_base();
  const Pose world_T_hinge = ref[static_cast<std::size_t>(s.parent_body)] * s.parent_T_hinge;
  const Eigen::Vector3d axis = world_T_hinge.rotation * s.axis;
  dJointID h = dJointCreateHinge(world, nullptr);
  dJointAttach(h, body, parent);
  dJointSetHingeAnchor(h, world_T_hinge.position.x(), world_T_hinge.position.y(), world_T_hinge.position.z());
  dJointSetHingeAxis(h, axis.x(), axis.y(), axis.z());
  const double offset = s.gain * q_ref[s.dof];
  angle_offset[static_cast<std::size_t>(b)] = offset;
  const double margin = std::abs(s.gain) * options.limit_margin;
  dJointSetHingeParam(h, dParamLoStop, s.lower - margin - offset);
  dJointSetHingeParam(h, dParamHiStop, s.upper + margin - offset);
  hinges[static_cast<std::size_t>(b)] = h;
  // The damper: an angular motor row with target velocity 0 and CFM 1/b. FMax = ∞: an
  // unbounded row (lo = −∞, hi = +∞), which ODE's LCP factorises with the hinges' rows
  // instead of pivoting on it.
  dJointID am = dJointCreateAMotor(world, nullptr);
  dJointAttach(am, body, parent);
  dJointSetAMotorMode(am, dAMotorUser);
  dJointSetAMotorNumAxes(am, 1);
  dJointSetAMotorAxis(am, 0, 1, axis.x(), axis.y(), axis.z());
  dJointSetAMotorParam(am, dParamVel, 0.0);
  dJointSetAMotorParam(am, dParamFMax, dInfinity);
  dJointSetAMotorParam(am, dParamCFM, 1.0 / options.joint_damping);
  dampers[static_cast<std::size_t>(b)] = am;
}

void Simulation::Impl::place_hand(const Pose& world_T_wrist, const Eigen::VectorXd& q) {
  const std::vector<Pose> init = layout.body_poses(world_T_wrist, q);
  for (int b = 0; b < static_cast<int>(bodies.size()); ++b) {
    const BodySpec& s = layout.bodies[static_cast<std::size_t>(b)];
    const Pose world_T_com = init[static_cast<std::size_t>(b)] * Pose(s.com, Eigen::Quaterniond::Identity());
    set_body_pose(bodies[static_cast<std::size_t>(b)], world_T_com.position, world_T_com.rotation);
    dBodySetLinearVel(bodies[static_cast<std::size_t>(b)], 0, 0, 0);
    dBodySetAngularVel(bodies[static_cast<std::size_t>(b)], 0, 0, 0);
  }
  sync_chain_bases();
}

void Simulation::Impl::sync_chain_bases() {
  const dReal* p = dBodyGetPosition(bodies[0]);
  const dReal* q = dBodyGetQuaternion(bodies[0]);
  const dReal* v = dBodyGetLinearVel(bodies[0]);
  const dReal* w = dBodyGetAngularVel(bodies[0]);
  for (dBodyID base : chain_bases) {
    dBodySetPosition(base, p[0], p[1], p[2]);
    dBodySetQuaternion(base, q);
    dBodySetLinearVel(base, v[0], v[1], v[2]);
    dBodySetAngularVel(base, w[0], w[1], w[2]);
  }
}

}  // namespace basin::sim

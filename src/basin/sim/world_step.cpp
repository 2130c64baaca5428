// One step of a Simulation: the wrist driven, the synergy's torques, the collision pass, ODE's
// step, then the instability checks (world.hpp). See world_impl.h.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <mutex>
#include <string>

#include <ode/ode.h>

#include "basin/hand/synergy.hpp"
#include "basin/sim/world_impl.h"

namespace basin::sim {

using detail::fmt;
using detail::set_body_pose;
using detail::trimesh_lock;
using detail::vec;

namespace {

bool finite_body(dBodyID b) {
  const dReal* p = dBodyGetPosition(b);
  const dReal* q = dBodyGetQuaternion(b);
  const dReal* v = dBodyGetLinearVel(b);
  const dReal* w = dBodyGetAngularVel(b);
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(p[i]) || !std::isfinite(v[i]) || !std::isfinite(w[i])) return false;
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(q[i])) return false;
  return true;
}

}  // namespace

void Simulation::Impl::check_stability() {
  auto at = [&](const std::string& what) { failure = what + " at t = " + fmt("%.3f s", time); };
  for (std::size_t b = 0; b < bodies.size(); ++b)
    if (!finite_body(bodies[b])) return at("non-finite state of hand body " + layout.bodies[b].name);
  if (object_body && !finite_body(object_body)) return at("non-finite object state");
  if (contacts.max_depth > options.max_penetration)
    return at("deep interpenetration (" + fmt("%.1f mm", 1e3 * contacts.max_depth) + " > " +
              fmt("%.1f mm", 1e3 * options.max_penetration) + ")");
  if (object_body) {
    const double v = vec(dBodyGetLinearVel(object_body)).norm();
    const double w = vec(dBodyGetAngularVel(object_body)).norm();
    if (v > options.max_object_speed) return at("object speed exploded (" + fmt("%.3g m/s", v) + ")");
    if (w > options.max_object_angular_speed) return at("object spin exploded (" + fmt("%.3g rad/s", w) + ")");
    if (vec(dBodyGetPosition(object_body)).z() < -0.05) return at("object fell through the table");
  }
  const Eigen::Vector3d w0 = vec(dBodyGetAngularVel(bodies[0]));
  for (std::size_t b = 1; b < bodies.size(); ++b) {
    const double w = (vec(dBodyGetAngularVel(bodies[b])) - w0).norm();
    if (w > options.max_link_angular_speed)
      return at("hand link " + layout.bodies[b].name + " spin exploded (" + fmt("%.3g rad/s", w) + ")");
    dVector3 a1, a2;
    dJointGetHingeAnchor(hinges[b], a1);
    dJointGetHingeAnchor2(hinges[b], a2);
    const double sep = (vec(a1) - vec(a2)).norm();
    if (!(sep <= options.max_joint_separation))
      return at("hinge " + layout.bodies[b].name + " separated (" + fmt("%.1f mm", 1e3 * sep) + ")");
  }
}

bool Simulation::Impl::step() {
  if (!failure.empty()) return false;
  const double h = options.time_step;
  // Kinematic wrist: exact current pose, velocity that reaches the target in one step.
  dBodyID wrist = bodies[0];
  set_body_pose(wrist, wrist_current.position, wrist_current.rotation);
  const Eigen::Vector3d v = (wrist_target.position - wrist_current.position) / h;
  Eigen::Quaterniond dq = wrist_target.rotation * wrist_current.rotation.conjugate();
  const Eigen::Vector3d w = quaternion_log(dq) / h;
  dBodySetLinearVel(wrist, v.x(), v.y(), v.z());
  dBodySetAngularVel(wrist, w.x(), w.y(), w.z());
  sync_chain_bases();
  // Adaptive synergy torques (Eq. 1 of hand/synergy.hpp).
  const hand::Synergy& syn = hand->synergy();
  const Eigen::VectorXd q = configuration();
  const double t = syn.transmission.dot(q);
  tension = std::min(options.max_tendon_tension, options.tendon_stiffness * std::max(0.0, tendon_command - t));
  for (std::size_t b = 1; b < bodies.size(); ++b) {
    const BodySpec& s = layout.bodies[b];
    const double tau = syn.transmission[s.dof] * tension - syn.stiffness[s.dof] * q[s.dof];
    dJointAddHingeTorque(hinges[b], tau / s.gain);
  }
  if (object_body) dBodyAddForce(object_body, object_force.x(), object_force.y(), object_force.z());
  // Contacts (trimesh collision serialised across threads, see trimesh_lock).
  reset_contacts();
  std::unique_lock<std::mutex> collision_lock = trimesh_lock(!trimesh_data.empty());
  if (object_space) {
    dSpaceCollide2(reinterpret_cast<dGeomID>(hand_space), reinterpret_cast<dGeomID>(object_space), this, &Impl::near_callback);
    flush_hand_object_contacts();
    dSpaceCollide2(reinterpret_cast<dGeomID>(object_space), table, this, &Impl::near_callback);
    flush_plane_contacts();
  }
  dSpaceCollide2(reinterpret_cast<dGeomID>(hand_space), table, this, &Impl::near_callback);
  if (dSpaceGetNumGeoms(obstacle_space) > 0) {
    dSpaceCollide2(reinterpret_cast<dGeomID>(hand_space), reinterpret_cast<dGeomID>(obstacle_space), this, &Impl::near_callback);
    if (object_space)
      dSpaceCollide2(reinterpret_cast<dGeomID>(object_space), reinterpret_cast<dGeomID>(obstacle_space), this, &Impl::near_callback);
  }
  if (collision_lock.owns_lock()) collision_lock.unlock();
  if (options.quickstep_iterations > 0) dWorldQuickStep(world, h);
  else dWorldStep(world, h);
  dJointGroupEmpty(contact_group);
  wrist_current = wrist_target;
  set_body_pose(wrist, wrist_current.position, wrist_current.rotation);
  sync_chain_bases();
  time += h;
  ++steps;
  check_stability();
  return failure.empty();
}

}  // namespace basin::sim

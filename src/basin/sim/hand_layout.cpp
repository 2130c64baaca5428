// HandModel → simulator bodies and hinges. See hand_layout.hpp and world.hpp.
#include "basin/sim/hand_layout.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Geometry>

namespace basin::sim {
namespace {

Pose rotation_about(const Eigen::Vector3d& axis, double angle) {
  return Pose(Eigen::Vector3d::Zero(), Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)));
}

Pose translation(const Eigen::Vector3d& t) { return Pose(t, Eigen::Quaterniond::Identity()); }

struct MassAccumulator {
  double mass = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();  // Σ m c
  std::vector<double> masses;
  std::vector<Eigen::Vector3d> coms;
  std::vector<Eigen::Matrix3d> inertias;  // about own com, body axes

  void add(const hand::Inertial& in, const Pose& body_T_link) {
    if (in.mass <= 0.0) return;
    const Eigen::Matrix3d r = body_T_link.rotation.toRotationMatrix();
    masses.push_back(in.mass);
    coms.push_back(body_T_link * in.com);
    inertias.push_back(r * in.inertia * r.transpose());
    mass += in.mass;
    first += in.mass * coms.back();
  }
  void finish(BodySpec& s) const {
    if (mass <= 0.0) {
      s.mass = 1e-3;
      s.com.setZero();
      s.inertia = 1e-9 * Eigen::Matrix3d::Identity();
      return;
    }
    s.mass = mass;
    s.com = first / mass;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < masses.size(); ++i) {
      const Eigen::Vector3d d = coms[i] - s.com;
      inertia += inertias[i] + masses[i] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    inertia = 0.5 * (inertia + inertia.transpose());
    // A floor keeps ODE's mass check happy for degenerate (point) inertias.
    inertia += 1e-10 * Eigen::Matrix3d::Identity();
    s.inertia = inertia;
  }
};

// HandLayout::build's state: the layout so far, the roll-link index of each link (-1: none)
// and the masses gathered for each body. Links are added in the hand's order, so a link's
// parent is placed before it.
struct LayoutBuilder {
  const hand::HandModel& hand;
  HandLayout out;
  std::vector<int> roll_of_link;
  std::vector<MassAccumulator> mass;

  explicit LayoutBuilder(const hand::HandModel& h) : hand(h) {
    const int nl = hand.num_links();
    out.link_body.assign(static_cast<std::size_t>(nl), -2);
    out.body_T_link.assign(static_cast<std::size_t>(nl), Pose());
    out.dof_body.assign(static_cast<std::size_t>(hand.num_dofs()), -1);
    out.reference_q = hand.clamp(Eigen::VectorXd::Zero(hand.num_dofs()));
    roll_of_link.assign(static_cast<std::size_t>(nl), -1);
  }

  [[noreturn]] static void fail(const hand::Joint& j, const std::string& why) {
    throw std::invalid_argument("simulator: joint '" + j.name + "': " + why);
  }

  // Body 0: the wrist link (link 0), at the wrist frame.
  void add_root() {
    BodySpec root;
    root.name = hand.link(hand.wrist_link()).name;
    root.main_link = hand.wrist_link();
    out.bodies.push_back(root);
    mass.emplace_back();
    out.link_body[0] = 0;
    out.body_T_link[0] = hand.root_T_wrist().inverse();
    out.bodies[0].links.push_back(0);
  }

  // Link i (> 0), by the type of the joint above it.
  void add_link(int i) {
    const hand::Joint& joint = hand.joint(i - 1);
    if (joint.type == hand::JointType::kPrismatic) fail(joint, "prismatic joints are not supported");
    if (joint.type == hand::JointType::kFixed) return add_fixed_link(i, joint);
    if (!joint.is_mimic) return add_actuated_link(i, joint);
    add_rolling_child(i, joint);
  }

  // A fixed joint: link i rides on its parent's body.
  void add_fixed_link(int i, const hand::Joint& joint) {
    const int p = joint.parent_link;
    const int b = out.link_body[static_cast<std::size_t>(p)];
    if (b < 0) fail(joint, "a fixed joint below a rolling joint's roll link is not supported");
    out.link_body[static_cast<std::size_t>(i)] = b;
    out.body_T_link[static_cast<std::size_t>(i)] = out.body_T_link[static_cast<std::size_t>(p)] * joint.parent_T_joint;
    out.bodies[static_cast<std::size_t>(b)].links.push_back(i);
  }

  // An actuated revolute joint: the first half of a rolling joint (link i its roll link), or a
  // plain hinge to a new body.
  void add_actuated_link(int i, const hand::Joint& joint) {
    const int p = joint.parent_link;
    const hand::Link& link = hand.link(i);
    const int pb = out.link_body[static_cast<std::size_t>(p)];
    if (pb < 0) fail(joint, "an actuated joint below a roll link is not supported");
    if (opens_rolling_joint(link, joint)) return add_roll_link(i, joint, pb);
    BodySpec s;
    s.name = link.name;
    s.main_link = i;
    s.links.push_back(i);
    s.parent_body = pb;
    s.dof = joint.dof;
    s.gain = joint.multiplier;
    if (s.gain != 1.0 || joint.offset != 0.0) fail(joint, "an actuated joint must have multiplier 1 and offset 0");
    s.parent_T_hinge = out.body_T_link[static_cast<std::size_t>(p)] * joint.parent_T_joint;
    s.axis = joint.axis.normalized();
    s.lower = hand.lower_limits()[s.dof];
    s.upper = hand.upper_limits()[s.dof];
    add_hinged_body(s, i, joint);
  }

  // Whether `link`, below actuated `joint`, is a roll link: no geometry, one child joint, a
  // mimic of the same coordinate with multiplier 1 and offset 0 (and `joint` has them too).
  bool opens_rolling_joint(const hand::Link& link, const hand::Joint& joint) const {
    if (!(link.shapes.empty() && link.child_joints.size() == 1)) return false;
    const hand::Joint& cj = hand.joint(link.child_joints[0]);
    return cj.type == hand::JointType::kRevolute && cj.is_mimic && cj.dof == joint.dof && cj.multiplier == 1.0 &&
           cj.offset == 0.0 && joint.multiplier == 1.0 && joint.offset == 0.0;
  }

  void add_roll_link(int i, const hand::Joint& joint, int pb) {
    const int p = joint.parent_link;
    RollLink r;
    r.link = i;
    r.parent_body = pb;
    r.parent_T_joint = out.body_T_link[static_cast<std::size_t>(p)] * joint.parent_T_joint;
    r.axis = joint.axis.normalized();
    r.dof = joint.dof;
    roll_of_link[static_cast<std::size_t>(i)] = static_cast<int>(out.roll_links.size());
    out.roll_links.push_back(r);
    out.link_body[static_cast<std::size_t>(i)] = -1;
  }

  // A mimic joint, which must close a rolling joint: link i on one hinge of gain 2 from the
  // roll link's parent body, carrying the roll link's mass.
  void add_rolling_child(int i, const hand::Joint& joint) {
    const int p = joint.parent_link;
    const hand::Link& link = hand.link(i);
    const int r_index = roll_of_link[static_cast<std::size_t>(p)];
    if (r_index < 0) fail(joint, "mimic joints are supported only as the second half of a rolling joint");
    const RollLink& r = out.roll_links[static_cast<std::size_t>(r_index)];
    const Eigen::Vector3d d = joint.parent_T_joint.position;
    if (rotation_angle(joint.parent_T_joint.rotation, Eigen::Quaterniond::Identity()) > 1e-9)
      fail(joint, "rolling joint halves must have parallel frames");
    if (joint.axis.normalized().dot(r.axis) < 1.0 - 1e-9) fail(joint, "rolling joint halves must have the same axis");
    if (std::abs(d.dot(r.axis)) > 1e-6) fail(joint, "a rolling joint's offset must be perpendicular to its axis");
    BodySpec s;
    s.name = link.name;
    s.main_link = i;
    s.links.push_back(i);
    s.parent_body = r.parent_body;
    s.dof = joint.dof;
    s.gain = 2.0;
    // Hinge at h = d/2 + ½·tan(θ*/2)·(axis × d), θ* the coordinate's limit of largest
    // magnitude: the child's pose is then exact at q = 0 and at q = θ* (see world.hpp).
    const double lo = hand.lower_limits()[joint.dof], hi = hand.upper_limits()[joint.dof];
    const double theta_star = std::abs(hi) >= std::abs(lo) ? hi : lo;
    const Eigen::Vector3d h = 0.5 * d + 0.5 * std::tan(0.5 * theta_star) * r.axis.cross(d);
    s.parent_T_hinge = r.parent_T_joint * translation(h);
    s.axis = r.axis;
    s.hinge_T_body = translation(d - h);
    s.lower = 2.0 * hand.lower_limits()[s.dof];
    s.upper = 2.0 * hand.upper_limits()[s.dof];
    add_hinged_body(s, i, joint);
    // The roll link's mass rides with the child (at its q = 0 place, child_T_roll = T(−d)).
    const hand::Link& roll_link = hand.link(r.link);
    if (roll_link.has_inertial) mass.back().add(roll_link.inertial, translation(-d));
  }

  // A new body on one hinge, carrying link i and driving coordinate s.dof; its index.
  int add_hinged_body(const BodySpec& s, int i, const hand::Joint& joint) {
    const int b = static_cast<int>(out.bodies.size());
    out.bodies.push_back(s);
    mass.emplace_back();
    out.link_body[static_cast<std::size_t>(i)] = b;
    out.body_T_link[static_cast<std::size_t>(i)] = Pose();
    if (out.dof_body[static_cast<std::size_t>(s.dof)] >= 0) fail(joint, "coordinate driven by two hinges");
    out.dof_body[static_cast<std::size_t>(s.dof)] = b;
    return b;
  }

  void check_coordinates() const {
    for (int k = 0; k < hand.num_dofs(); ++k)
      if (out.dof_body[static_cast<std::size_t>(k)] < 0)
        throw std::invalid_argument("simulator: coordinate '" + hand.dof_name(k) + "' drives no simulated hinge");
  }

  // Each body's mass, centre of mass and inertia from its links' (and roll links') inertials.
  void add_masses() {
    for (int i = 0; i < hand.num_links(); ++i) {
      const int b = out.link_body[static_cast<std::size_t>(i)];
      if (b < 0) continue;
      const hand::Link& link = hand.link(i);
      if (link.has_inertial) mass[static_cast<std::size_t>(b)].add(link.inertial, out.body_T_link[static_cast<std::size_t>(i)]);
    }
    for (std::size_t b = 0; b < out.bodies.size(); ++b) mass[b].finish(out.bodies[b]);
  }
};

}  // namespace

HandLayout HandLayout::build(const hand::HandModel& hand) {
  LayoutBuilder builder(hand);
  builder.add_root();
  for (int i = 1; i < hand.num_links(); ++i) builder.add_link(i);
  builder.check_coordinates();
  builder.add_masses();
  HandLayout& out = builder.out;
  // Body 0 is kinematic: its origin stays at the wrist frame (mass is irrelevant).
  out.bodies[0].com.setZero();
  if (out.bodies.size() < 2) throw std::invalid_argument("simulator: the hand has no movable joint");
  return std::move(out);
}

std::vector<Pose> HandLayout::body_poses(const Pose& world_T_wrist, const Eigen::VectorXd& q) const {
  std::vector<Pose> out(bodies.size());
  out[0] = world_T_wrist;
  for (std::size_t b = 1; b < bodies.size(); ++b) {
    const BodySpec& s = bodies[b];
    out[b] = out[static_cast<std::size_t>(s.parent_body)] * s.parent_T_hinge * rotation_about(s.axis, s.gain * q[s.dof]) *
             s.hinge_T_body;
  }
  return out;
}

std::vector<Pose> HandLayout::link_poses(const std::vector<Pose>& world_T_body, const Eigen::VectorXd& q) const {
  std::vector<Pose> out(link_body.size());
  for (std::size_t l = 0; l < link_body.size(); ++l) {
    const int b = link_body[l];
    if (b >= 0) out[l] = world_T_body[static_cast<std::size_t>(b)] * body_T_link[l];
  }
  for (const RollLink& r : roll_links)
    out[static_cast<std::size_t>(r.link)] =
        world_T_body[static_cast<std::size_t>(r.parent_body)] * r.parent_T_joint * rotation_about(r.axis, q[r.dof]);
  return out;
}

}  // namespace basin::sim

// basin/hand/hand_model.hpp — the hand's description: links, joints, geometry, synergy.
//
// A HandModel is immutable once loaded and may be shared by any number of threads; all
// per-query state lives in a HandData (kinematics.hpp), one per thread (Pinocchio's
// Model/Data split). Nothing here is specific to the Pisa/IIT SoftHand: any URDF with a
// matching synergy file loads.
//
// Files
//   * URDF (read with urdfdom): links with <collision> boxes, cylinders or spheres (meshes
//     are refused), optional <inertial>; joints fixed, revolute or prismatic (continuous,
//     floating and planar are refused), revolute and prismatic with <limit>. A joint with
//     <mimic joint="J" multiplier="m" offset="c"/> follows J: position = m·q_J + c.
//   * synergy file (JSON):
//       {"format_version": 1,
//        "wrist_link": "wrist",            // where the arm attaches (world_T_wrist)
//        "palm_link": "palm",              // optional, the palm frame
//        "actuator_reduction": 4.5,        // a_r > 0
//        "joints": [{"name": "thumb_abd_joint", "transmission": 1.3, "stiffness": 1.0}, ...],
//        "closed_joints": [...],           // optional, see synergy.hpp
//        "contact_links": [...],           // links that may carry contact models
//        "hand": "...", "comment": "..."}  // optional, free text
//     Every movable joint of the URDF that is not a mimic joint must be listed in "joints",
//     exactly once; the order of "joints" is the order of the configuration vector q.
//
// Frames and units
//   * Link frames are the URDF's. A joint's child frame, at joint position θ, is
//       parent_T_child(θ) = parent_T_joint · Rot(axis, θ)   (revolute, θ in rad)
//       parent_T_child(θ) = parent_T_joint · Trans(axis·θ)  (prismatic, θ in m)
//     where parent_T_joint is the URDF <origin> (rpy = fixed-axis roll, pitch, yaw).
//   * The wrist link's pose in the world, world_T_wrist, places the hand. The wrist must be
//     the root or hang from it by fixed joints only.
//   * Lengths in metres, angles in radians, masses in kg, inertia in kg·m².
//
// Errors: files that are missing or malformed, a tree that is not a tree (no root, two
// roots, a link with two parents, a cycle), unknown names, non-finite or out-of-range
// numbers → basin::FileError naming the file and the offending element.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/core/pose.hpp"

namespace basin::hand {

enum class ShapeType { kBox, kSphere, kCylinder };

/// A convex collision primitive centred at the origin of its own frame s:
///   box       |x| ≤ half_extents.x, |y| ≤ half_extents.y, |z| ≤ half_extents.z;
///   sphere    |p| ≤ radius;
///   cylinder  x² + y² ≤ radius², |z| ≤ half_length (axis z, as in URDF).
struct Shape {
  ShapeType type = ShapeType::kBox;
  Pose link_T_shape;                                       ///< the URDF <collision><origin>
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  ///< box only
  double radius = 0.0;                                     ///< sphere, cylinder
  double half_length = 0.0;                                ///< cylinder

  /// Radius of the smallest sphere about the shape's origin that contains it.
  double bounding_radius() const;
  double volume() const;
  /// Inertia of a solid shape of mass m about its centre, in the shape frame's axes.
  Eigen::Matrix3d solid_inertia(double mass) const;
};

/// Mass properties of a link (the URDF <inertial>), expressed in the link frame.
struct Inertial {
  double mass = 0.0;                                  ///< kg; 0 when the URDF gives none
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass, link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the COM, link-frame axes
};

struct Link {
  std::string name;
  int parent_joint = -1;          ///< index into HandModel::joints(); −1 for the root
  std::vector<int> child_joints;  ///< indices into HandModel::joints()
  std::vector<Shape> shapes;      ///< collision geometry; empty for a pure frame
  bool has_inertial = false;
  Inertial inertial;
};

enum class JointType { kFixed, kRevolute, kPrismatic };

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Pose parent_T_joint;                              ///< the URDF <origin>
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< unit, in the child frame
  double lower = 0.0, upper = 0.0;                  ///< the joint's own limits (rad or m)
  double effort = 0.0, velocity = 0.0;              ///< URDF <limit> effort, velocity
  double damping = 0.0, friction = 0.0;             ///< URDF <dynamics>
  /// The configuration coordinate driving this joint: position = multiplier·q[dof] + offset.
  /// −1 for a fixed joint. An actuated joint has multiplier 1, offset 0.
  int dof = -1;
  double multiplier = 1.0;
  double offset = 0.0;
  bool is_mimic = false;
  /// Derived on loading, for fast kinematics: parent_T_joint.rotation ⊗ (0, axis), and the
  /// axis in the parent frame (parent_T_joint.rotation · axis).
  Eigen::Quaterniond origin_axis = Eigen::Quaterniond(0, 1, 0, 0);
  Eigen::Vector3d origin_axis_vector = Eigen::Vector3d::UnitX();

  bool movable() const { return type != JointType::kFixed; }
  /// Joint position for a configuration coordinate value.
  double position(double q_dof) const { return multiplier * q_dof + offset; }
};

/// The adaptive synergy (soft synergy) of an underactuated hand: one tendon, driven by
/// the motor through a reduction a_r, pulls on every coordinate i with transmission
/// ratio R_i against a spring of stiffness K_i. See synergy.hpp for the equations.
struct Synergy {
  Eigen::VectorXd transmission;     ///< R (a row vector 1×D, stored as a column)
  Eigen::VectorXd stiffness;        ///< diagonal of K, all > 0
  double actuator_reduction = 1.0;  ///< a_r
  std::vector<int> closed_dofs;     ///< coordinates that reach a limit exactly at σ = 1
  /// λ₁: the synergy multiplier at σ = 1 (see synergy.hpp); derived on loading.
  double closing_multiplier = 0.0;
};

class HandModel {
 public:
  /// Loads a URDF and its synergy file. Throws basin::FileError (see the header comment).
  static HandModel load(const std::string& urdf_path, const std::string& synergy_path);
  /// Same from in-memory text; `urdf_name` and `synergy_name` stand for the files in errors.
  static HandModel from_strings(const std::string& urdf_xml, const std::string& synergy_json,
                                const std::string& urdf_name = "<urdf>",
                                const std::string& synergy_name = "<synergy>");
  /// The shipped Pisa/IIT SoftHand: data_path("hands/softhand.urdf") and
  /// data_path("hands/softhand.synergy.json").
  static HandModel softhand();

  const std::string& name() const { return name_; }

  // --- tree -----------------------------------------------------------------------------
  /// Links in topological order: links()[0] is the root, every parent before its children,
  /// and for i ≥ 1 link i's parent joint is joint i − 1.
  const std::vector<Link>& links() const { return links_; }
  /// Joints in the same order: joints()[j].child_link == j + 1.
  const std::vector<Joint>& joints() const { return joints_; }
  int num_links() const { return static_cast<int>(links_.size()); }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  const Link& link(int i) const { return links_.at(static_cast<std::size_t>(i)); }
  const Joint& joint(int j) const { return joints_.at(static_cast<std::size_t>(j)); }
  /// Index of a link / joint by name, −1 if there is none.
  int find_link(const std::string& name) const;
  int find_joint(const std::string& name) const;
  /// Same, throwing std::invalid_argument naming the unknown link / joint.
  int link_index(const std::string& name) const;
  int joint_index(const std::string& name) const;
  /// Joints from the root to `link`, root side first.
  const std::vector<int>& chain(int link) const {
    return chains_.at(static_cast<std::size_t>(link));
  }

  // --- configuration --------------------------------------------------------------------
  /// D, the number of configuration coordinates (19 for the SoftHand).
  int num_dofs() const { return static_cast<int>(dof_joints_.size()); }
  /// The actuated (non-mimic) joint of coordinate k; its name names the coordinate.
  int dof_joint(int k) const { return dof_joints_.at(static_cast<std::size_t>(k)); }
  const std::string& dof_name(int k) const {
    return joints_[static_cast<std::size_t>(dof_joint(k))].name;
  }
  /// Index of the coordinate driven by the actuated joint `joint_name`, −1 if none.
  int find_dof(const std::string& joint_name) const;
  /// Coordinate limits: the actuated joint's limits intersected with those its mimic
  /// joints impose through their multiplier and offset.
  const Eigen::VectorXd& lower_limits() const { return lower_; }
  const Eigen::VectorXd& upper_limits() const { return upper_; }
  /// Throws std::invalid_argument naming the coordinate if q has the wrong size, a
  /// non-finite entry, or an entry outside [lower, upper] by more than `tolerance`.
  void check_configuration(const Eigen::VectorXd& q, double tolerance = 1e-9) const;
  /// q clamped into the limits (same size required; throws std::invalid_argument).
  Eigen::VectorXd clamp(const Eigen::VectorXd& q) const;

  // --- synergy, special links -----------------------------------------------------------
  const Synergy& synergy() const { return synergy_; }
  int wrist_link() const { return wrist_link_; }
  /// The palm link, or −1 if the synergy file names none.
  int palm_link() const { return palm_link_; }
  /// Links that may carry contact models, in the synergy file's order.
  const std::vector<int>& contact_links() const { return contact_links_; }
  /// The wrist's pose in the root frame (identity when the wrist is the root).
  const Pose& root_T_wrist() const { return root_T_wrist_; }
  /// Total number of collision shapes over all links.
  int num_shapes() const { return num_shapes_; }

 private:
  friend class HandModelBuilder;
  HandModel() = default;

  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<std::vector<int>> chains_;
  std::vector<int> dof_joints_;
  Eigen::VectorXd lower_, upper_;
  Synergy synergy_;
  int wrist_link_ = 0;
  int palm_link_ = -1;
  std::vector<int> contact_links_;
  Pose root_T_wrist_;
  int num_shapes_ = 0;
};

}  // namespace basin::hand

// basin/hand/kinematics.hpp — forward kinematics of a HandModel, and its inverse for one link.
//
// Conventions
//   * q ∈ R^D is the configuration (model.num_dofs() coordinates, in the synergy file's
//     order). Joint j's position is joints()[j].multiplier·q[dof] + offset (mimic joints).
//   * world_T_wrist is the pose of the wrist link (where the arm attaches) in the world.
//     Every link's pose follows from the tree (model.links() is topologically sorted):
//         world_T_root            = world_T_wrist · root_T_wrist⁻¹
//         world_T_link[child(j)]  = world_T_link[parent(j)] · parent_T_joint(j) · M_j(θ_j)
//     with M_j a rotation by θ_j about the joint axis (revolute) or a translation by
//     θ_j·axis (prismatic).
//
// This is the paper's forward kinematics k_i^for(h_w, h_c) (Eq. 21), h_w = world_T_wrist,
// h_c = q. Two implementations of the same recursion:
//   * forward_kinematics(model, data, world_T_wrist, q): double, fast path (≈ 0.7 µs for the
//     SoftHand's 35 links on one core), checks q at the boundary, fills data.world_T_link;
//   * forward_kinematics_t<T>(...): header template on the scalar T (double, ceres::Jet, …)
//     for automatic differentiation. It does not check q (it sits inside a cost function:
//     validate bounds outside, e.g. with HandModel::check_configuration, or by the
//     optimiser's bounds). T needs sin, cos (found by ADL for Jets) and arithmetic with
//     double. With ceres::Jet<double, 25> (6 wrist + 19 joint derivatives) all 35 links cost
//     ≈ 45 µs; link_pose_t walks a single link's chain when fewer links are needed.
//
// Threads: a HandModel is shared read-only; each thread owns its HandData.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "basin/core/pose.hpp"
#include "basin/hand/hand_model.hpp"

namespace basin::hand {

/// A collision shape posed in the world (filled by update_geometry).
struct PosedShape {
  Eigen::Matrix3d world_R_shape = Eigen::Matrix3d::Identity();  ///< columns: shape axes in world
  Eigen::Matrix3d shape_R_world = Eigen::Matrix3d::Identity();  ///< its transpose
  Eigen::Vector3d world_p_shape = Eigen::Vector3d::Zero();      ///< shape centre in world
  Eigen::Vector3d aabb_min = Eigen::Vector3d::Zero();           ///< world axis-aligned bounds
  Eigen::Vector3d aabb_max = Eigen::Vector3d::Zero();
  int link = -1;   ///< owning link
  int shape = -1;  ///< index into links()[link].shapes
};

/// Per-thread workspace of one HandModel (Pinocchio's Data).
class HandData {
 public:
  explicit HandData(const HandModel& model);

  /// Pose of every link in the world, indexed like model.links(); written by
  /// forward_kinematics.
  std::vector<Pose> world_T_link;
  /// The arguments of the last forward_kinematics.
  Pose world_T_wrist;
  Eigen::VectorXd q;

  /// Every collision shape in the world, links in order, and the bounds of them all;
  /// valid once update_geometry has run after the last forward_kinematics (the geometry
  /// queries in geometry.hpp call it themselves when needed).
  std::vector<PosedShape> shapes;
  Eigen::Vector3d aabb_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d aabb_max = Eigen::Vector3d::Zero();
  bool geometry_current = false;
  /// shapes[shape_begin[l] .. shape_begin[l + 1]) belong to link l.
  std::vector<int> shape_begin;

  /// Scratch of forward_kinematics: sin and cos of half of each coordinate.
  std::vector<double> scratch_sin, scratch_cos;

  int num_links() const { return static_cast<int>(world_T_link.size()); }
  /// Throws std::invalid_argument unless this data was made for a model of this shape.
  void check_matches(const HandModel& model) const;
};

/// Fills data.world_T_link for every link (see the header comment; Eq. 21's k^for). Throws
/// std::invalid_argument if q has the wrong size, is not finite or is outside the limits
/// (tolerance 1e-9), or if `data` was made for another model.
void forward_kinematics(const HandModel& model, HandData& data, const Pose& world_T_wrist,
                        const Eigen::VectorXd& q);

/// Poses every collision shape of data's last forward_kinematics (data.shapes, bounds).
void update_geometry(const HandModel& model, HandData& data);

/// wrist_T_link(q) for one link (walks only that link's chain). Checks q like
/// forward_kinematics.
Pose wrist_T_link(const HandModel& model, int link, const Eigen::VectorXd& q);

/// The inverse used to seed grasps (paper, Sec. VI.B): the wrist pose that puts `link` at
/// world_T_link with configuration q:  world_T_wrist = world_T_link · wrist_T_link(q)⁻¹.
/// Checks q and the link index (std::invalid_argument).
Pose wrist_pose_from_link(const HandModel& model, int link, const Pose& world_T_link,
                          const Eigen::VectorXd& q);

// --- templated kinematics (automatic differentiation) ------------------------------------

namespace detail {

/// q ⊗ (0, v) ⊗ q⁻¹ for a unit quaternion q of scalar T and a constant vector v, with as few
/// T×T products as possible (9): v + w·t + u × t, t = 2 u × v.
template <typename T>
Eigen::Matrix<T, 3, 1> rotate_constant(const Eigen::Quaternion<T>& q, const Eigen::Vector3d& v) {
  const T ux = q.x(), uy = q.y(), uz = q.z();
  const T tx = T(2.0) * (uy * v.z() - uz * v.y());
  const T ty = T(2.0) * (uz * v.x() - ux * v.z());
  const T tz = T(2.0) * (ux * v.y() - uy * v.x());
  return Eigen::Matrix<T, 3, 1>(v.x() + q.w() * tx + (uy * tz - uz * ty),
                                v.y() + q.w() * ty + (uz * tx - ux * tz),
                                v.z() + q.w() * tz + (ux * ty - uy * tx));
}

/// a ⊗ b for a quaternion of scalar T and a constant one.
template <typename T>
Eigen::Quaternion<T> multiply_constant(const Eigen::Quaternion<T>& a, const Eigen::Quaterniond& b) {
  return Eigen::Quaternion<T>(a.w() * b.w() - a.x() * b.x() - a.y() * b.y() - a.z() * b.z(),
                              a.w() * b.x() + a.x() * b.w() + a.y() * b.z() - a.z() * b.y(),
                              a.w() * b.y() - a.x() * b.z() + a.y() * b.w() + a.z() * b.x(),
                              a.w() * b.z() + a.x() * b.y() - a.y() * b.x() + a.z() * b.w());
}

/// Rotation of parent_T_child for a revolute joint turned by θ, from c = cos(θ/2) and
/// s = sin(θ/2): origin ⊗ (c, s·axis) = c·origin + s·(origin ⊗ (0, axis)).
template <typename T>
Eigen::Quaternion<T> revolute_rotation(const Joint& joint, const T& c, const T& s) {
  const Eigen::Quaterniond& a = joint.parent_T_joint.rotation;
  const Eigen::Quaterniond& b = joint.origin_axis;
  return Eigen::Quaternion<T>(c * a.w() + s * b.w(), c * a.x() + s * b.x(), c * a.y() + s * b.y(),
                              c * a.z() + s * b.z());
}

/// world_T_child = world_T_parent · parent_T_joint · M(θ), θ = multiplier·q_dof + offset.
template <typename T>
void compose_joint(const PoseT<T>& world_T_parent, const Joint& joint, const T& q_dof,
                   PoseT<T>& world_T_child) {
  using std::cos;
  using std::sin;
  world_T_child.position = world_T_parent.position +
                           rotate_constant(world_T_parent.rotation, joint.parent_T_joint.position);
  switch (joint.type) {
    case JointType::kFixed:
      world_T_child.rotation =
          multiply_constant(world_T_parent.rotation, joint.parent_T_joint.rotation);
      break;
    case JointType::kRevolute: {
      const T half = (T(joint.multiplier) * q_dof + T(joint.offset)) * T(0.5);
      world_T_child.rotation =
          world_T_parent.rotation * revolute_rotation(joint, T(cos(half)), T(sin(half)));
      break;
    }
    case JointType::kPrismatic: {
      const T theta = T(joint.multiplier) * q_dof + T(joint.offset);
      world_T_child.position +=
          rotate_constant(world_T_parent.rotation, joint.origin_axis_vector) * theta;
      world_T_child.rotation =
          multiply_constant(world_T_parent.rotation, joint.parent_T_joint.rotation);
      break;
    }
  }
}

}  // namespace detail

/// parent_T_child of joint `joint` when its coordinate has value q_dof.
template <typename T>
PoseT<T> joint_transform_t(const Joint& joint, const T& q_dof) {
  PoseT<T> parent_T_child;
  detail::compose_joint(PoseT<T>(), joint, q_dof, parent_T_child);
  return parent_T_child;
}

/// Pose of the root link for a wrist pose: world_T_wrist · root_T_wrist⁻¹.
template <typename T>
PoseT<T> world_T_root_t(const HandModel& model, const PoseT<T>& world_T_wrist) {
  return world_T_wrist * model.root_T_wrist().inverse().template cast<T>();
}

/// Every link's pose for wrist pose world_T_wrist and configuration q[0 .. D); resizes
/// world_T_link to model.num_links(). Same recursion as forward_kinematics.
template <typename T>
void forward_kinematics_t(const HandModel& model, const PoseT<T>& world_T_wrist, const T* q,
                          std::vector<PoseT<T>>& world_T_link) {
  const auto& joints = model.joints();
  world_T_link.resize(static_cast<std::size_t>(model.num_links()));
  world_T_link[0] = world_T_root_t(model, world_T_wrist);
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    const T q_dof = joint.dof >= 0 ? q[joint.dof] : T(0);
    detail::compose_joint(world_T_link[static_cast<std::size_t>(joint.parent_link)], joint, q_dof,
                          world_T_link[j + 1]);
  }
}

template <typename T>
void forward_kinematics_t(const HandModel& model, const PoseT<T>& world_T_wrist,
                          const Eigen::Matrix<T, Eigen::Dynamic, 1>& q,
                          std::vector<PoseT<T>>& world_T_link) {
  forward_kinematics_t(model, world_T_wrist, q.data(), world_T_link);
}

/// One link's pose, walking only its chain (cheaper than all links for a single link).
template <typename T>
PoseT<T> link_pose_t(const HandModel& model, int link, const PoseT<T>& world_T_wrist, const T* q) {
  PoseT<T> world_T_current = world_T_root_t(model, world_T_wrist);
  for (int j : model.chain(link)) {
    const Joint& joint = model.joints()[static_cast<std::size_t>(j)];
    const T q_dof = joint.dof >= 0 ? q[joint.dof] : T(0);
    PoseT<T> world_T_child;
    detail::compose_joint(world_T_current, joint, q_dof, world_T_child);
    world_T_current = world_T_child;
  }
  return world_T_current;
}

/// wrist_T_link(q), templated.
template <typename T>
PoseT<T> wrist_T_link_t(const HandModel& model, int link, const T* q) {
  return link_pose_t(model, link, PoseT<T>(), q);
}

/// world_T_wrist = world_T_link · wrist_T_link(q)⁻¹, templated (no checks).
template <typename T>
PoseT<T> wrist_pose_from_link_t(const HandModel& model, int link, const PoseT<T>& world_T_link,
                                const T* q) {
  return world_T_link * wrist_T_link_t(model, link, q).inverse();
}

}  // namespace basin::hand

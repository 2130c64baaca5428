#include "basin/hand/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace basin::hand {

HandData::HandData(const HandModel& model)
    : world_T_link(static_cast<std::size_t>(model.num_links())),
      q(Eigen::VectorXd::Zero(model.num_dofs())) {
  shape_begin.assign(static_cast<std::size_t>(model.num_links()) + 1, 0);
  for (int l = 0; l < model.num_links(); ++l) {
    shape_begin[static_cast<std::size_t>(l) + 1] =
        shape_begin[static_cast<std::size_t>(l)] + static_cast<int>(model.link(l).shapes.size());
    for (int s = 0; s < static_cast<int>(model.link(l).shapes.size()); ++s) {
      PosedShape posed;
      posed.link = l;
      posed.shape = s;
      shapes.push_back(posed);
    }
  }
  scratch_sin.resize(static_cast<std::size_t>(model.num_dofs()));
  scratch_cos.resize(static_cast<std::size_t>(model.num_dofs()));
}

void HandData::check_matches(const HandModel& model) const {
  if (num_links() != model.num_links() || static_cast<int>(shapes.size()) != model.num_shapes() ||
      q.size() != model.num_dofs()) {
    throw std::invalid_argument("HandData was made for another hand model than '" + model.name() +
                                "'");
  }
}

namespace {
void check_pose(const Pose& pose, const char* what) {
  if (!pose.position.allFinite() || !pose.rotation.coeffs().allFinite())
    throw std::invalid_argument(std::string(what) + " is not finite");
  if (!(pose.rotation.norm() > 0.5))
    throw std::invalid_argument(std::string(what) + " has a degenerate quaternion");
}
}  // namespace

void forward_kinematics(const HandModel& model, HandData& data, const Pose& world_T_wrist,
                        const Eigen::VectorXd& q) {
  data.check_matches(model);
  model.check_configuration(q);
  check_pose(world_T_wrist, "world_T_wrist");
  data.q = q;
  data.world_T_wrist = world_T_wrist.normalized();
  data.geometry_current = false;

  // sin, cos of the half angle once per coordinate, reused by its mimic joints when they
  // copy it unchanged (the SoftHand's rolling joints).
  for (int k = 0; k < model.num_dofs(); ++k) {
    const double half = 0.5 * q[k];
    data.scratch_sin[static_cast<std::size_t>(k)] = std::sin(half);
    data.scratch_cos[static_cast<std::size_t>(k)] = std::cos(half);
  }
  // Eq. 21's k^for: world_T_link for every link, root first.
  data.world_T_link[0] = data.world_T_wrist * model.root_T_wrist().inverse();
  const auto& joints = model.joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    const Pose& world_T_parent = data.world_T_link[static_cast<std::size_t>(joint.parent_link)];
    Pose& world_T_child = data.world_T_link[j + 1];
    if (joint.type == JointType::kRevolute && joint.multiplier == 1.0 && joint.offset == 0.0) {
      const std::size_t k = static_cast<std::size_t>(joint.dof);
      world_T_child.position =
          world_T_parent.position + world_T_parent.rotation * joint.parent_T_joint.position;
      world_T_child.rotation =
          world_T_parent.rotation *
          detail::revolute_rotation(joint, data.scratch_cos[k], data.scratch_sin[k]);
    } else {
      detail::compose_joint(world_T_parent, joint, joint.dof >= 0 ? q[joint.dof] : 0.0,
                            world_T_child);
    }
  }
}

void update_geometry(const HandModel& model, HandData& data) {
  data.check_matches(model);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (PosedShape& posed : data.shapes) {
    const Shape& shape = model.link(posed.link).shapes[static_cast<std::size_t>(posed.shape)];
    const Pose world_T_shape =
        data.world_T_link[static_cast<std::size_t>(posed.link)] * shape.link_T_shape;
    posed.world_R_shape = world_T_shape.rotation.toRotationMatrix();
    posed.shape_R_world = posed.world_R_shape.transpose();
    posed.world_p_shape = world_T_shape.position;
    Eigen::Vector3d extent = Eigen::Vector3d::Zero();
    switch (shape.type) {
      case ShapeType::kBox:
        extent = posed.world_R_shape.cwiseAbs() * shape.half_extents;
        break;
      case ShapeType::kSphere:
        extent.setConstant(shape.radius);
        break;
      case ShapeType::kCylinder: {
        const Eigen::Vector3d a = posed.world_R_shape.col(2);
        for (int i = 0; i < 3; ++i)
          extent[i] = std::abs(a[i]) * shape.half_length +
                      shape.radius * std::sqrt(std::max(0.0, 1.0 - a[i] * a[i]));
        break;
      }
    }
    posed.aabb_min = posed.world_p_shape - extent;
    posed.aabb_max = posed.world_p_shape + extent;
    lo = lo.cwiseMin(posed.aabb_min);
    hi = hi.cwiseMax(posed.aabb_max);
  }
  data.aabb_min = lo;
  data.aabb_max = hi;
  data.geometry_current = true;
}

Pose wrist_T_link(const HandModel& model, int link, const Eigen::VectorXd& q) {
  if (link < 0 || link >= model.num_links())
    throw std::invalid_argument("link index " + std::to_string(link) + " is out of range");
  model.check_configuration(q);
  return wrist_T_link_t<double>(model, link, q.data()).normalized();
}

Pose wrist_pose_from_link(const HandModel& model, int link, const Pose& world_T_link,
                          const Eigen::VectorXd& q) {
  check_pose(world_T_link, "world_T_link");
  return (world_T_link.normalized() * wrist_T_link(model, link, q).inverse()).normalized();
}

}  // namespace basin::hand

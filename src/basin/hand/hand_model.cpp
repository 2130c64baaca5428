#include "basin/hand/hand_model.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/hand/hand_model_builder.h"

namespace basin::hand {

// --- Shape ------------------------------------------------------------------------------

double Shape::bounding_radius() const {
  switch (type) {
    case ShapeType::kBox:
      return half_extents.norm();
    case ShapeType::kSphere:
      return radius;
    case ShapeType::kCylinder:
      return std::hypot(radius, half_length);
  }
  return 0.0;
}

double Shape::volume() const {
  switch (type) {
    case ShapeType::kBox:
      return 8.0 * half_extents.prod();
    case ShapeType::kSphere:
      return 4.0 / 3.0 * M_PI * radius * radius * radius;
    case ShapeType::kCylinder:
      return M_PI * radius * radius * 2.0 * half_length;
  }
  return 0.0;
}

Eigen::Matrix3d Shape::solid_inertia(double mass) const {
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  switch (type) {
    case ShapeType::kBox: {
      const Eigen::Vector3d s2 = (2.0 * half_extents).cwiseAbs2();
      inertia.diagonal() << s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y();
      inertia *= mass / 12.0;
      break;
    }
    case ShapeType::kSphere:
      inertia.diagonal().setConstant(0.4 * mass * radius * radius);
      break;
    case ShapeType::kCylinder: {
      const double length = 2.0 * half_length;
      const double side = mass * (3.0 * radius * radius + length * length) / 12.0;
      inertia.diagonal() << side, side, 0.5 * mass * radius * radius;
      break;
    }
  }
  return inertia;
}

// --- HandModel accessors ----------------------------------------------------------------

int HandModel::find_link(const std::string& name) const {
  for (int i = 0; i < num_links(); ++i)
    if (links_[static_cast<std::size_t>(i)].name == name) return i;
  return -1;
}

int HandModel::find_joint(const std::string& name) const {
  for (int j = 0; j < num_joints(); ++j)
    if (joints_[static_cast<std::size_t>(j)].name == name) return j;
  return -1;
}

int HandModel::link_index(const std::string& name) const {
  const int i = find_link(name);
  if (i < 0) throw std::invalid_argument("hand '" + name_ + "' has no link named '" + name + "'");
  return i;
}

int HandModel::joint_index(const std::string& name) const {
  const int j = find_joint(name);
  if (j < 0) throw std::invalid_argument("hand '" + name_ + "' has no joint named '" + name + "'");
  return j;
}

int HandModel::find_dof(const std::string& joint_name) const {
  for (int k = 0; k < num_dofs(); ++k)
    if (dof_name(k) == joint_name) return k;
  return -1;
}

void HandModel::check_configuration(const Eigen::VectorXd& q, double tolerance) const {
  if (q.size() != num_dofs()) {
    throw std::invalid_argument("hand configuration has " + std::to_string(q.size()) +
                                " values, hand '" + name_ + "' has " + std::to_string(num_dofs()) +
                                " joints");
  }
  for (int k = 0; k < num_dofs(); ++k) {
    const double v = q[k];
    if (!std::isfinite(v))
      throw std::invalid_argument("hand configuration: " + dof_name(k) + " is not finite");
    if (v < lower_[k] - tolerance || v > upper_[k] + tolerance) {
      std::ostringstream msg;
      msg.precision(10);
      msg << "hand configuration: " << dof_name(k) << " = " << v << " is outside its limits ["
          << lower_[k] << ", " << upper_[k] << "]";
      throw std::invalid_argument(msg.str());
    }
  }
}

Eigen::VectorXd HandModel::clamp(const Eigen::VectorXd& q) const {
  if (q.size() != num_dofs()) {
    throw std::invalid_argument("hand configuration has " + std::to_string(q.size()) +
                                " values, hand '" + name_ + "' has " + std::to_string(num_dofs()) +
                                " joints");
  }
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

HandModel HandModel::load(const std::string& urdf_path, const std::string& synergy_path) {
  const std::string urdf_xml = read_file(urdf_path);
  const std::string synergy_json = read_file(synergy_path);
  return from_strings(urdf_xml, synergy_json, urdf_path, synergy_path);
}

HandModel HandModel::softhand() {
  return load(data_path("hands/softhand.urdf"), data_path("hands/softhand.synergy.json"));
}

// --- loading ----------------------------------------------------------------------------

namespace {

/// Collects urdfdom's console_bridge messages during one parse, so that the FileError can
/// say what urdfdom found wrong instead of printing it to stderr. console_bridge's output
/// handler is process-wide: parses are serialised and the previous handler restored.
class CaptureConsole : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex& console_mutex() {
  static std::mutex m;
  return m;
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? sep : "") + parts[i];
  return out;
}

bool finite3(double a, double b, double c) {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

}  // namespace

// --- HandModelBuilder: the URDF half (the synergy file's is in synergy_io.cpp) ------------

HandModel HandModelBuilder::build(const std::string& urdf_xml, const std::string& synergy_json) {
  const urdf::ModelInterfaceSharedPtr urdf_model = parse_urdf(urdf_xml);
  const std::vector<std::string> joint_order = joint_file_order(urdf_xml);
  HandModel model;
  model.name_ = urdf_model->getName();
  build_tree(*urdf_model, joint_order, model);
  resolve_dofs(model);
  read_synergy(synergy_json, model);
  finish(model);
  return model;
}

void HandModelBuilder::urdf_error(const std::string& what) const {
  throw FileError(urdf_name_, what);
}

void HandModelBuilder::synergy_error(const std::string& what) const {
  throw FileError(synergy_name_, what);
}

urdf::ModelInterfaceSharedPtr HandModelBuilder::parse_urdf(const std::string& xml) const {
  CaptureConsole capture;
  urdf::ModelInterfaceSharedPtr model;
  {
    std::lock_guard<std::mutex> lock(console_mutex());
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&capture);
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      capture.messages.push_back(e.what());
      model.reset();
    }
    console_bridge::useOutputHandler(previous);
  }
  if (!model) {
    std::string why =
        capture.messages.empty() ? "urdfdom could not parse it" : join(capture.messages, "; ");
    if (why.find("No root link found") != std::string::npos)
      why += " (every link has a parent: the joints form a cycle)";
    if (why.find("Two root links") != std::string::npos)
      why += " (a link that no joint attaches to the tree)";
    urdf_error("not a valid URDF: " + why);
  }
  if (!model->getRoot()) urdf_error("not a valid URDF: no root link");
  return model;
}

/// Joint names in document order (urdfdom keeps them in a map, sorted by name).
std::vector<std::string> HandModelBuilder::joint_file_order(const std::string& xml) {
  std::vector<std::string> names;
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return names;
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    if (const char* name = e->Attribute("name")) names.emplace_back(name);
  }
  return names;
}

Pose HandModelBuilder::to_pose(const urdf::Pose& p, const std::string& what) const {
  const auto& t = p.position;
  const auto& r = p.rotation;
  if (!finite3(t.x, t.y, t.z) || !finite3(r.x, r.y, r.z) || !std::isfinite(r.w))
    urdf_error(what + ": origin is not finite");
  Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
  if (!(q.norm() > 0.5)) urdf_error(what + ": origin rotation is degenerate");
  return Pose(Eigen::Vector3d(t.x, t.y, t.z), q.normalized());
}

Shape HandModelBuilder::to_shape(const urdf::Collision& collision,
                                 const std::string& link_name) const {
  const std::string what = "link [" + link_name + "] collision";
  if (!collision.geometry) urdf_error(what + " has no geometry");
  Shape shape;
  shape.link_T_shape = to_pose(collision.origin, what);
  const auto positive = [&](double v, const char* field) {
    if (!std::isfinite(v) || !(v > 0.0))
      urdf_error(what + ": " + field + " = " + std::to_string(v) +
                 " is not a positive finite number");
    return v;
  };
  switch (collision.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*collision.geometry);
      shape.type = ShapeType::kBox;
      shape.half_extents = 0.5 * Eigen::Vector3d(positive(box.dim.x, "box size x"),
                                                 positive(box.dim.y, "box size y"),
                                                 positive(box.dim.z, "box size z"));
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(*collision.geometry);
      shape.type = ShapeType::kSphere;
      shape.radius = positive(sphere.radius, "sphere radius");
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*collision.geometry);
      shape.type = ShapeType::kCylinder;
      shape.radius = positive(cylinder.radius, "cylinder radius");
      shape.half_length = 0.5 * positive(cylinder.length, "cylinder length");
      break;
    }
    case urdf::Geometry::MESH:
    default:
      urdf_error(what +
                 ": mesh geometry is not supported (use box, cylinder or sphere primitives)");
  }
  return shape;
}

void HandModelBuilder::build_tree(const urdf::ModelInterface& urdf_model,
                                  const std::vector<std::string>& joint_order, HandModel& model) {
  // A tree: every link the child of at most one joint, all reachable from one root.
  std::map<std::string, std::string> parent_joint_of;  // child link -> joint
  for (const auto& [name, joint] : urdf_model.joints_) {
    const std::string& child = joint->child_link_name;
    if (urdf_model.links_.count(joint->parent_link_name) == 0)
      urdf_error("joint [" + name + "] names an unknown parent link [" + joint->parent_link_name +
                 "]");
    if (urdf_model.links_.count(child) == 0)
      urdf_error("joint [" + name + "] names an unknown child link [" + child + "]");
    if (joint->parent_link_name == child)
      urdf_error("joint [" + name + "] connects link [" + child + "] to itself");
    const auto [it, inserted] = parent_joint_of.emplace(child, name);
    if (!inserted) {
      urdf_error("link [" + child + "] is the child of two joints, [" + it->second + "] and [" +
                 name + "]: the links do not form a tree (a cycle or a second parent)");
    }
  }
  std::map<std::string, int> file_rank;
  for (std::size_t i = 0; i < joint_order.size(); ++i)
    file_rank.emplace(joint_order[i], static_cast<int>(i));
  std::map<std::string, std::vector<const urdf::Joint*>> children;  // parent link -> joints
  for (const auto& [name, joint] : urdf_model.joints_)
    children[joint->parent_link_name].push_back(joint.get());
  for (auto& [parent, list] : children) {
    std::sort(list.begin(), list.end(), [&](const urdf::Joint* a, const urdf::Joint* b) {
      const auto ra = file_rank.count(a->name) ? file_rank.at(a->name) : 1 << 30;
      const auto rb = file_rank.count(b->name) ? file_rank.at(b->name) : 1 << 30;
      return ra != rb ? ra < rb : a->name < b->name;
    });
  }

  // Depth-first preorder from the root: parents before children, chains contiguous.
  const std::string root = urdf_model.getRoot()->name;
  std::set<std::string> visited;
  std::vector<std::pair<std::string, const urdf::Joint*>> stack{{root, nullptr}};
  while (!stack.empty()) {
    const auto [link_name, via] = stack.back();
    stack.pop_back();
    if (!visited.insert(link_name).second)
      urdf_error("link [" + link_name + "] is reached twice: the joints form a cycle");
    add_link(*urdf_model.links_.at(link_name), via, model);
    const auto it = children.find(link_name);
    if (it != children.end())
      for (auto j = it->second.rbegin(); j != it->second.rend(); ++j)
        stack.emplace_back((*j)->child_link_name, *j);
  }
  for (const auto& [name, link] : urdf_model.links_) {
    if (!visited.count(name))
      urdf_error("link [" + name + "] is not connected to the root link [" + root +
                 "] (the joints form a cycle)");
  }
}

// A link (its shapes, then its inertial) and the joint it hangs from, appended to the model.
void HandModelBuilder::add_link(const urdf::Link& urdf_link, const urdf::Joint* via,
                                HandModel& model) {
  Link link;
  link.name = urdf_link.name;
  for (const auto& collision : urdf_link.collision_array)
    if (collision) link.shapes.push_back(to_shape(*collision, link.name));
  if (urdf_link.inertial) read_inertial(*urdf_link.inertial, link);
  if (via) {
    const Joint joint = read_joint(*via, model);
    model.links_[static_cast<std::size_t>(joint.parent_link)].child_joints.push_back(
        static_cast<int>(model.joints_.size()));
    link.parent_joint = static_cast<int>(model.joints_.size());
    model.joints_.push_back(joint);
  }
  model.links_.push_back(std::move(link));
}

// The link's mass, centre of mass and inertia, the inertia turned into the link frame.
void HandModelBuilder::read_inertial(const urdf::Inertial& in, Link& link) const {
  const std::string what = "link [" + link.name + "] inertial";
  if (!std::isfinite(in.mass) || in.mass < 0.0)
    urdf_error(what + ": mass " + std::to_string(in.mass) + " is not a finite number >= 0");
  if (!finite3(in.ixx, in.ixy, in.ixz) || !finite3(in.iyy, in.iyz, in.izz))
    urdf_error(what + ": inertia is not finite");
  const Pose link_T_inertial = to_pose(in.origin, what);
  Eigen::Matrix3d inertia;
  inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Matrix3d r = link_T_inertial.rotation.toRotationMatrix();
  link.has_inertial = true;
  link.inertial.mass = in.mass;
  link.inertial.com = link_T_inertial.position;
  link.inertial.inertia = r * inertia * r.transpose();
}

// The joint `via` into the link about to be appended: its type, links, origin and, when it
// moves, its axis, limits, dynamics and mimic.
Joint HandModelBuilder::read_joint(const urdf::Joint& via, const HandModel& model) {
  Joint joint;
  joint.name = via.name;
  const std::string what = "joint [" + joint.name + "]";
  switch (via.type) {
    case urdf::Joint::FIXED:
      joint.type = JointType::kFixed;
      break;
    case urdf::Joint::REVOLUTE:
      joint.type = JointType::kRevolute;
      break;
    case urdf::Joint::PRISMATIC:
      joint.type = JointType::kPrismatic;
      break;
    case urdf::Joint::CONTINUOUS:
      urdf_error(what + " is continuous: basin needs limits on every joint (use revolute)");
    default:
      urdf_error(what + " has an unsupported type (floating, planar or unknown)");
  }
  joint.parent_link = model.find_link(via.parent_link_name);
  joint.child_link = static_cast<int>(model.links_.size());
  joint.parent_T_joint = to_pose(via.parent_to_joint_origin_transform, what);
  if (joint.movable()) read_motion(via, what, joint);
  joint.origin_axis = joint.parent_T_joint.rotation *
                      Eigen::Quaterniond(0.0, joint.axis.x(), joint.axis.y(), joint.axis.z());
  joint.origin_axis_vector = joint.parent_T_joint.rotation * joint.axis;
  return joint;
}

// A movable joint's axis, limits, dynamics and mimic (its source is resolved later).
void HandModelBuilder::read_motion(const urdf::Joint& via, const std::string& what, Joint& joint) {
  const Eigen::Vector3d axis(via.axis.x, via.axis.y, via.axis.z);
  if (!axis.allFinite() || !(axis.norm() > 1e-12))
    urdf_error(what + ": axis is zero or not finite");
  joint.axis = axis.normalized();
  if (!via.limits) urdf_error(what + " has no <limit>");
  const urdf::JointLimits& lim = *via.limits;
  if (!std::isfinite(lim.lower) || !std::isfinite(lim.upper))
    urdf_error(what + ": limits are not finite");
  if (lim.lower > lim.upper) {
    urdf_error(what + ": lower limit " + std::to_string(lim.lower) + " > upper limit " +
               std::to_string(lim.upper));
  }
  if (!std::isfinite(lim.effort) || !std::isfinite(lim.velocity))
    urdf_error(what + ": effort or velocity limit is not finite");
  joint.lower = lim.lower;
  joint.upper = lim.upper;
  joint.effort = lim.effort;
  joint.velocity = lim.velocity;
  if (via.dynamics) {
    if (!std::isfinite(via.dynamics->damping) || !std::isfinite(via.dynamics->friction))
      urdf_error(what + ": dynamics are not finite");
    joint.damping = via.dynamics->damping;
    joint.friction = via.dynamics->friction;
  }
  if (via.mimic) {
    joint.is_mimic = true;
    joint.multiplier = via.mimic->multiplier;
    joint.offset = via.mimic->offset;
    if (!std::isfinite(joint.multiplier) || !std::isfinite(joint.offset))
      urdf_error(what + ": mimic multiplier or offset is not finite");
    mimic_source_.emplace(joint.name, via.mimic->joint_name);
  }
}

/// Coordinates: one per movable non-mimic joint, ordered later by the synergy file.
void HandModelBuilder::resolve_dofs(HandModel& model) const {
  for (Joint& joint : model.joints_) {
    if (!joint.is_mimic) continue;
    const std::string& source = mimic_source_.at(joint.name);
    const int s = model.find_joint(source);
    if (s < 0) urdf_error("joint [" + joint.name + "] mimics an unknown joint [" + source + "]");
    const Joint& src = model.joints_[static_cast<std::size_t>(s)];
    if (!src.movable())
      urdf_error("joint [" + joint.name + "] mimics the fixed joint [" + source + "]");
    if (src.is_mimic)
      urdf_error("joint [" + joint.name + "] mimics [" + source +
                 "], which is itself a mimic joint");
  }
}

void HandModelBuilder::finish(HandModel& model) const {
  model.chains_.assign(model.links_.size(), {});
  for (std::size_t i = 1; i < model.links_.size(); ++i) {
    const Joint& joint = model.joints_[static_cast<std::size_t>(model.links_[i].parent_joint)];
    model.chains_[i] = model.chains_[static_cast<std::size_t>(joint.parent_link)];
    model.chains_[i].push_back(model.links_[i].parent_joint);
  }
  Pose root_T_wrist;
  for (int j : model.chains_[static_cast<std::size_t>(model.wrist_link_)]) {
    const Joint& joint = model.joints_[static_cast<std::size_t>(j)];
    if (joint.movable())
      synergy_error("\"wrist_link\" [" +
                    model.links_[static_cast<std::size_t>(model.wrist_link_)].name +
                    "] hangs from the root through the movable joint [" + joint.name + "]");
    root_T_wrist = root_T_wrist * joint.parent_T_joint;
  }
  model.root_T_wrist_ = root_T_wrist.normalized();
  model.num_shapes_ = 0;
  for (const Link& link : model.links_) model.num_shapes_ += static_cast<int>(link.shapes.size());
}

HandModel HandModel::from_strings(const std::string& urdf_xml, const std::string& synergy_json,
                                  const std::string& urdf_name, const std::string& synergy_name) {
  return HandModelBuilder(urdf_name, synergy_name).build(urdf_xml, synergy_json);
}

}  // namespace basin::hand

// The synergy file's reader: HandModelBuilder's synergy half (hand_model_builder.h). It
// reads the file's keys in a fixed order, each checked against the URDF already built:
// the special links, the coordinates with their transmission and stiffness, the coordinate
// limits (intersected with the mimic joints'), the closed coordinates and λ₁, the contact
// links. The first failed check throws basin::FileError naming the synergy file.
#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "basin/core/error.hpp"
#include "basin/hand/hand_model_builder.h"

namespace basin::hand {

void HandModelBuilder::read_synergy(const std::string& text, HandModel& model) const {
  const json doc = parse_synergy(text);
  check_synergy_keys(doc);
  read_special_links(doc, model);
  read_joints(doc, model);
  resolve_limits(model);
  read_closed_joints(doc, model);
  read_contact_links(doc, model);
}

// The JSON document; a parse error names the last key (and "name") read before it.
HandModelBuilder::json HandModelBuilder::parse_synergy(const std::string& text) const {
  json doc;
  std::string last_key, last_name;  // where a parse error happened, for the message
  try {
    doc = json::parse(text, [&](int, json::parse_event_t event, json& parsed) {
      if (event == json::parse_event_t::key) last_key = parsed.get<std::string>();
      if (event == json::parse_event_t::value && last_key == "name" && parsed.is_string())
        last_name = parsed.get<std::string>();
      return true;
    });
  } catch (const json::exception& e) {
    std::string where;
    if (!last_key.empty())
      where = " (at key \"" + last_key + "\"" +
              (last_name.empty() ? "" : ", after name \"" + last_name + "\"") + ")";
    synergy_error(std::string("not valid JSON: ") + e.what() + where);
  }
  return doc;
}

// An object of known keys only, of format version 1.
void HandModelBuilder::check_synergy_keys(const json& doc) const {
  if (!doc.is_object()) synergy_error("the synergy file must hold a JSON object");
  static const std::set<std::string> known{
      "format_version",     "hand",   "comment",       "wrist_link",   "palm_link",
      "actuator_reduction", "joints", "closed_joints", "contact_links"};
  for (const auto& item : doc.items())
    if (!known.count(item.key())) synergy_error("unknown key \"" + item.key() + "\"");
  if (!doc.contains("format_version") || !doc["format_version"].is_number_integer() ||
      doc["format_version"].get<int>() != 1)
    synergy_error("\"format_version\" must be 1");
}

// A field's value as a finite number (T = double) or a string (T = std::string).
template <typename T>
T HandModelBuilder::synergy_value(const json& v, const std::string& what) const {
  if constexpr (std::is_same_v<T, double>) {
    if (!v.is_number()) synergy_error(what + " must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) synergy_error(what + " is not finite");
    return x;
  } else {
    if (!v.is_string()) synergy_error(what + " must be a string");
    return v.get<std::string>();
  }
}

// The index of the URDF's link `name`.
int HandModelBuilder::synergy_link(const HandModel& model, const std::string& name,
                                   const std::string& what) const {
  const int i = model.find_link(name);
  if (i < 0) synergy_error(what + ": unknown link [" + name + "] (not in " + urdf_name_ + ")");
  return i;
}

// The wrist and palm links and the actuator's reduction.
void HandModelBuilder::read_special_links(const json& doc, HandModel& model) const {
  if (!doc.contains("wrist_link")) synergy_error("missing \"wrist_link\"");
  const std::string wrist = synergy_value<std::string>(doc["wrist_link"], "\"wrist_link\"");
  model.wrist_link_ = synergy_link(model, wrist, "\"wrist_link\"");
  if (doc.contains("palm_link")) {
    const std::string palm = synergy_value<std::string>(doc["palm_link"], "\"palm_link\"");
    model.palm_link_ = synergy_link(model, palm, "\"palm_link\"");
  }

  if (!doc.contains("actuator_reduction")) synergy_error("missing \"actuator_reduction\"");
  model.synergy_.actuator_reduction =
      synergy_value<double>(doc["actuator_reduction"], "\"actuator_reduction\"");
  if (!(model.synergy_.actuator_reduction > 0.0))
    synergy_error("\"actuator_reduction\" must be > 0");
}

// The coordinates in the file's order, each with its transmission R_i and stiffness K_i;
// every movable non-mimic joint of the URDF must be one of them.
void HandModelBuilder::read_joints(const json& doc, HandModel& model) const {
  if (!doc.contains("joints") || !doc["joints"].is_array() || doc["joints"].empty())
    synergy_error("\"joints\" must be a non-empty array");
  std::vector<double> r, k;
  for (std::size_t i = 0; i < doc["joints"].size(); ++i)
    read_joint_entry(doc["joints"][i], i, model, r, k);
  check_every_joint_listed(model);
  const int d = static_cast<int>(r.size());
  model.synergy_.transmission = Eigen::Map<const Eigen::VectorXd>(r.data(), d);
  model.synergy_.stiffness = Eigen::Map<const Eigen::VectorXd>(k.data(), d);
}

// joints[i]: an actuated joint listed once, its transmission and its positive stiffness.
void HandModelBuilder::read_joint_entry(const json& entry, std::size_t i, HandModel& model,
                                        std::vector<double>& r, std::vector<double>& k) const {
  const std::string where = "joints[" + std::to_string(i) + "]";
  if (!entry.is_object()) synergy_error(where + " must be an object");
  for (const auto& item : entry.items())
    if (item.key() != "name" && item.key() != "transmission" && item.key() != "stiffness")
      synergy_error(where + ": unknown key \"" + item.key() + "\"");
  if (!entry.contains("name") || !entry.contains("transmission") || !entry.contains("stiffness"))
    synergy_error(where + " needs \"name\", \"transmission\" and \"stiffness\"");
  const std::string name = synergy_value<std::string>(entry["name"], where + ".name");
  const int j = model.find_joint(name);
  if (j < 0) synergy_error(where + ": unknown joint [" + name + "] (not in " + urdf_name_ + ")");
  const Joint& joint = model.joints_[static_cast<std::size_t>(j)];
  if (!joint.movable()) synergy_error(where + ": joint [" + name + "] is fixed");
  if (joint.is_mimic)
    synergy_error(where + ": joint [" + name + "] is a mimic joint; list the joint it follows");
  if (std::find(model.dof_joints_.begin(), model.dof_joints_.end(), j) != model.dof_joints_.end())
    synergy_error(where + ": joint [" + name + "] is listed twice");
  const double ri =
      synergy_value<double>(entry["transmission"], where + ".transmission (" + name + ")");
  const double ki = synergy_value<double>(entry["stiffness"], where + ".stiffness (" + name + ")");
  if (!(ki > 0.0)) synergy_error(where + ".stiffness (" + name + ") must be > 0");
  model.dof_joints_.push_back(j);
  r.push_back(ri);
  k.push_back(ki);
}

void HandModelBuilder::check_every_joint_listed(const HandModel& model) const {
  for (const Joint& joint : model.joints_) {
    if (joint.movable() && !joint.is_mimic &&
        std::find(model.dof_joints_.begin(), model.dof_joints_.end(),
                  model.find_joint(joint.name)) == model.dof_joints_.end()) {
      synergy_error("joint [" + joint.name + "] of " + urdf_name_ + " is missing from \"joints\"");
    }
  }
}

// The coordinate of every joint, and the coordinate limits: the actuated joint's,
// intersected with those each mimic joint's multiplier and offset impose.
void HandModelBuilder::resolve_limits(HandModel& model) const {
  const int d = static_cast<int>(model.dof_joints_.size());
  model.lower_.resize(d);
  model.upper_.resize(d);
  for (int i = 0; i < d; ++i) {
    Joint& joint =
        model.joints_[static_cast<std::size_t>(model.dof_joints_[static_cast<std::size_t>(i)])];
    joint.dof = i;
    model.lower_[i] = joint.lower;
    model.upper_[i] = joint.upper;
  }
  for (Joint& joint : model.joints_) {
    if (!joint.is_mimic) continue;
    const int source = model.find_joint(mimic_source_.at(joint.name));
    const int i = model.joints_[static_cast<std::size_t>(source)].dof;
    joint.dof = i;
    if (joint.multiplier == 0.0) {
      if (joint.offset < joint.lower || joint.offset > joint.upper)
        urdf_error("joint [" + joint.name + "]: mimic offset is outside its own limits");
      continue;
    }
    double lo = (joint.lower - joint.offset) / joint.multiplier;
    double hi = (joint.upper - joint.offset) / joint.multiplier;
    if (lo > hi) std::swap(lo, hi);
    model.lower_[i] = std::max(model.lower_[i], lo);
    model.upper_[i] = std::min(model.upper_[i], hi);
    if (model.lower_[i] > model.upper_[i])
      urdf_error("the limits of mimic joint [" + joint.name + "] leave no range for joint [" +
                 model.dof_name(i) + "]");
  }
}

// The closed coordinates and λ₁ (synergy.hpp, Eq. 4): the largest multiplier at which a
// closed coordinate reaches its limit in the direction of its transmission.
void HandModelBuilder::read_closed_joints(const json& doc, HandModel& model) const {
  const std::vector<int> closed = closed_dofs(doc, model);
  double lambda1 = 0.0;
  for (int i : closed) {
    const double ri = model.synergy_.transmission[i];
    const double limit = ri > 0.0 ? model.upper_[i] : model.lower_[i];
    const double lambda = limit * model.synergy_.stiffness[i] / ri;
    if (!(lambda > 0.0)) {
      synergy_error("joint [" + model.dof_name(i) +
                    "] cannot close: its limit in the direction of its transmission (" +
                    std::to_string(limit) + ") is not beyond 0");
    }
    lambda1 = std::max(lambda1, lambda);
  }
  model.synergy_.closed_dofs = closed;
  model.synergy_.closing_multiplier = lambda1;
}

// "closed_joints" when the file has it, else every coordinate of non-zero transmission.
std::vector<int> HandModelBuilder::closed_dofs(const json& doc, const HandModel& model) const {
  std::vector<int> closed;
  if (doc.contains("closed_joints")) {
    if (!doc["closed_joints"].is_array() || doc["closed_joints"].empty())
      synergy_error("\"closed_joints\" must be a non-empty array of joint names");
    for (const json& v : doc["closed_joints"]) {
      const std::string name = synergy_value<std::string>(v, "\"closed_joints\" entry");
      const int i = model.find_dof(name);
      if (i < 0) synergy_error("\"closed_joints\": [" + name + "] is not one of \"joints\"");
      if (std::find(closed.begin(), closed.end(), i) != closed.end())
        synergy_error("\"closed_joints\": [" + name + "] is listed twice");
      if (model.synergy_.transmission[i] == 0.0)
        synergy_error("\"closed_joints\": [" + name +
                      "] has transmission 0, so the tendon never closes it");
      closed.push_back(i);
    }
  } else {
    for (int i = 0; i < model.num_dofs(); ++i)
      if (model.synergy_.transmission[i] != 0.0) closed.push_back(i);
    if (closed.empty()) synergy_error("every transmission is 0: the tendon moves no joint");
  }
  return closed;
}

// The links that may carry contact models: each has collision geometry, each listed once.
void HandModelBuilder::read_contact_links(const json& doc, HandModel& model) const {
  if (!doc.contains("contact_links") || !doc["contact_links"].is_array())
    synergy_error("\"contact_links\" must be an array of link names");
  for (const json& v : doc["contact_links"]) {
    const std::string name = synergy_value<std::string>(v, "\"contact_links\" entry");
    const int i = synergy_link(model, name, "\"contact_links\"");
    if (model.links_[static_cast<std::size_t>(i)].shapes.empty())
      synergy_error("\"contact_links\": link [" + name + "] has no collision geometry");
    if (std::find(model.contact_links_.begin(), model.contact_links_.end(), i) !=
        model.contact_links_.end())
      synergy_error("\"contact_links\": link [" + name + "] is listed twice");
    model.contact_links_.push_back(i);
  }
}

}  // namespace basin::hand

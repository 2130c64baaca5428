// basin/hand/hand_model_builder.h — internal (a .h, so not installed): the builder that
// turns urdfdom's model and the synergy JSON into a HandModel. Its URDF half lives in
// hand_model.cpp, its synergy-file half in synergy_io.cpp; every check is one of its steps.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include "basin/hand/hand_model.hpp"

namespace basin::hand {

/// Builds a HandModel from urdfdom's model and the synergy JSON; every check lives here.
class HandModelBuilder {
 public:
  HandModelBuilder(const std::string& urdf_name, const std::string& synergy_name)
      : urdf_name_(urdf_name), synergy_name_(synergy_name) {}

  HandModel build(const std::string& urdf_xml, const std::string& synergy_json);

 private:
  using json = nlohmann::json;

  [[noreturn]] void urdf_error(const std::string& what) const;
  [[noreturn]] void synergy_error(const std::string& what) const;

  // --- the URDF (hand_model.cpp) --------------------------------------------------------
  urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml) const;
  static std::vector<std::string> joint_file_order(const std::string& xml);
  Pose to_pose(const urdf::Pose& p, const std::string& what) const;
  Shape to_shape(const urdf::Collision& collision, const std::string& link_name) const;
  void build_tree(const urdf::ModelInterface& urdf_model,
                  const std::vector<std::string>& joint_order, HandModel& model);
  void add_link(const urdf::Link& urdf_link, const urdf::Joint* via, HandModel& model);
  void read_inertial(const urdf::Inertial& in, Link& link) const;
  Joint read_joint(const urdf::Joint& via, const HandModel& model);
  void read_motion(const urdf::Joint& via, const std::string& what, Joint& joint);
  void resolve_dofs(HandModel& model) const;
  void finish(HandModel& model) const;

  // --- the synergy file (synergy_io.cpp) ------------------------------------------------
  void read_synergy(const std::string& text, HandModel& model) const;
  json parse_synergy(const std::string& text) const;
  void check_synergy_keys(const json& doc) const;
  template <typename T>
  T synergy_value(const json& v, const std::string& what) const;
  int synergy_link(const HandModel& model, const std::string& name, const std::string& what) const;
  void read_special_links(const json& doc, HandModel& model) const;
  void read_joints(const json& doc, HandModel& model) const;
  void read_joint_entry(const json& entry, std::size_t i, HandModel& model, std::vector<double>& r,
                        std::vector<double>& k) const;
  void check_every_joint_listed(const HandModel& model) const;
  void resolve_limits(HandModel& model) const;
  void read_closed_joints(const json& doc, HandModel& model) const;
  std::vector<int> closed_dofs(const json& doc, const HandModel& model) const;
  void read_contact_links(const json& doc, HandModel& model) const;

  std::string urdf_name_, synergy_name_;
  std::map<std::string, std::string> mimic_source_;  // mimic joint -> joint it follows
};

}  // namespace basin::hand

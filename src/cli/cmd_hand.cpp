// basin hand — summary of a hand description; link poses and collision mesh at a motor position.
//
//   basin hand                                   summary of the shipped SoftHand
//   basin hand --hand H.urdf --synergy H.json    summary of another hand
//   basin hand --sigma 0.5 --out links.json      every link's pose, wrist at identity:
//       {"links": [{"name": ..., "position": [x, y, z], "quaternion": [w, x, y, z]}, ...]}
//   basin hand --sigma 1 --export-mesh hand.ply  the posed collision geometry (PLY)
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "basin/core/io.hpp"
#include "basin/formats/json_io.h"
#include "basin/hand/geometry.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/hand/synergy.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {

namespace {

struct HandOptions {
  std::string urdf;
  std::string synergy;
  double sigma = 0.0;
  bool sigma_given = false;
  std::string out;
  std::string mesh;
};

const char* joint_type_name(hand::JointType t) {
  switch (t) {
    case hand::JointType::kFixed:
      return "fixed";
    case hand::JointType::kRevolute:
      return "revolute";
    case hand::JointType::kPrismatic:
      return "prismatic";
  }
  return "?";
}

std::string shape_text(const hand::Shape& s) {
  char buf[160];
  switch (s.type) {
    case hand::ShapeType::kBox:
      std::snprintf(buf, sizeof buf, "box %.4gx%.4gx%.4g", 2 * s.half_extents.x(),
                    2 * s.half_extents.y(), 2 * s.half_extents.z());
      break;
    case hand::ShapeType::kSphere:
      std::snprintf(buf, sizeof buf, "sphere r%.4g", s.radius);
      break;
    case hand::ShapeType::kCylinder:
      std::snprintf(buf, sizeof buf, "cylinder r%.4g l%.4g", s.radius, 2 * s.half_length);
      break;
  }
  return buf;
}

void print_summary(const hand::HandModel& model, std::ostream& out) {
  const hand::Synergy& syn = model.synergy();
  char line[256];
  out << "hand " << model.name() << ": " << model.num_dofs() << " coordinates, "
      << model.num_joints() << " joints, " << model.num_links() << " links, " << model.num_shapes()
      << " collision shapes\n";
  out << "wrist link: " << model.link(model.wrist_link()).name
      << (model.palm_link() >= 0 ? ", palm link: " + model.link(model.palm_link()).name
                                 : std::string())
      << "\n";
  std::snprintf(line, sizeof line,
                "synergy: actuator reduction %.4g, closing multiplier lambda1 = %.6g (sigma = 1)\n",
                syn.actuator_reduction, syn.closing_multiplier);
  out << line;
  out << "\ncoordinates (q, in synergy-file order):\n";
  std::snprintf(line, sizeof line, "  %3s  %-24s %10s %10s %8s %8s %12s\n", "#", "joint", "lower",
                "upper", "R", "K", "q(sigma=1)");
  out << line;
  const Eigen::VectorXd closed = hand::free_space_closing(model, 1.0);
  for (int k = 0; k < model.num_dofs(); ++k) {
    std::snprintf(line, sizeof line, "  %3d  %-24s %10.6f %10.6f %8.4g %8.4g %12.6f\n", k,
                  model.dof_name(k).c_str(), model.lower_limits()[k], model.upper_limits()[k],
                  syn.transmission[k], syn.stiffness[k], closed[k]);
    out << line;
  }
  out << "\njoints:\n";
  for (const hand::Joint& j : model.joints()) {
    out << "  " << j.name << " (" << joint_type_name(j.type)
        << "): " << model.link(j.parent_link).name << " -> " << model.link(j.child_link).name;
    if (j.movable()) {
      std::snprintf(line, sizeof line, ", axis [%g %g %g], limits [%.6g, %.6g]", j.axis.x(),
                    j.axis.y(), j.axis.z(), j.lower, j.upper);
      out << line;
      if (j.is_mimic)
        out << ", mimics " << model.dof_name(j.dof) << " x" << j.multiplier
            << (j.offset != 0.0 ? " + offset" : "");
    }
    out << "\n";
  }
  out << "\nlinks:\n";
  for (const hand::Link& l : model.links()) {
    out << "  " << l.name;
    if (l.has_inertial) {
      std::snprintf(line, sizeof line, " (%.4g kg)", l.inertial.mass);
      out << line;
    }
    for (const hand::Shape& s : l.shapes) out << ", " << shape_text(s);
    out << "\n";
  }
  out << "\ncontact links:";
  for (int l : model.contact_links()) out << " " << model.link(l).name;
  out << "\n";
}

std::string link_poses_json(const hand::HandModel& model, const hand::HandData& data) {
  nlohmann::json links = nlohmann::json::array();
  for (int l = 0; l < model.num_links(); ++l) {
    const Pose& pose = data.world_T_link[static_cast<std::size_t>(l)];
    Eigen::Quaterniond q = pose.rotation.normalized();
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // same rotation; w ≥ 0 reads better
    nlohmann::json link = formats::position_quaternion_json(Pose(pose.position, q));
    link["name"] = model.link(l).name;
    links.push_back(std::move(link));
  }
  return nlohmann::json{{"links", links}}.dump(2) + "\n";
}

void run_hand(const HandOptions& opt) {
  if (opt.urdf.empty() != opt.synergy.empty())
    throw UsageError("--hand and --synergy go together (give both or neither)");
  const hand::HandModel model =
      opt.urdf.empty() ? hand::HandModel::softhand() : hand::HandModel::load(opt.urdf, opt.synergy);
  const Eigen::VectorXd q = hand::free_space_closing(model, opt.sigma);  // validates sigma
  if (opt.out.empty() && opt.mesh.empty()) {
    print_summary(model, std::cout);
    if (opt.sigma_given) {
      std::cout << "\nq(sigma = " << opt.sigma << "):";
      for (int k = 0; k < model.num_dofs(); ++k) std::cout << " " << q[k];
      std::cout << "\n";
    }
    return;
  }
  hand::HandData data(model);
  hand::forward_kinematics(model, data, Pose::identity(), q);
  if (!opt.out.empty()) {
    write_file_atomic(opt.out, link_poses_json(model, data));
    std::cout << "wrote " << opt.out << ": " << model.num_links()
              << " link poses at sigma = " << opt.sigma << "\n";
  }
  if (!opt.mesh.empty()) {
    if (file_extension(opt.mesh) != ".ply")
      throw UsageError("--export-mesh writes PLY: give a file name ending in .ply");
    const hand::HandMesh mesh = hand::collision_mesh(model, data);
    hand::save_ply(opt.mesh, mesh);
    std::cout << "wrote " << opt.mesh << ": " << mesh.vertices.size() << " vertices, "
              << mesh.triangles.size() << " triangles at sigma = " << opt.sigma << "\n";
  }
}

}  // namespace

void add_hand_command(CLI::App& app) {
  auto opt = std::make_shared<HandOptions>();
  CLI::App* sub = app.add_subcommand("hand",
                                     "Summary of a hand description (joints, limits, links, "
                                     "synergy); with --out or --export-mesh, the link poses "
                                     "or the collision geometry at motor position --sigma "
                                     "(free-space closing, wrist at identity).");
  sub->add_option("--hand", opt->urdf, "hand URDF (default: the shipped Pisa/IIT SoftHand)");
  sub->add_option("--synergy", opt->synergy, "synergy JSON of --hand (required with --hand)");
  sub->add_option("--sigma", opt->sigma, "motor position in [0, 1]: 0 open, 1 closed (default 0)");
  sub->add_option(
      "--out", opt->out,
      "write every link's pose (wrist at identity) as JSON: {\"links\": [{\"name\": ..., "
      "\"position\": [x, y, z], \"quaternion\": [w, x, y, z]}, ...]}");
  sub->add_option("--export-mesh", opt->mesh, "write the posed collision geometry as a PLY mesh");
  sub->callback([opt, sub] {
    HandOptions o = *opt;
    o.sigma_given = sub->count("--sigma") > 0;
    run_hand(o);
  });
}

}  // namespace basin::cli

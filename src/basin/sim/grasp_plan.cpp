// Grasp plans: JSON I/O and trajectory interpolation. See grasp_plan.hpp.
#include "basin/sim/grasp_plan.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"

namespace basin::sim {
namespace {

using nlohmann::json;

template <typename W>
std::size_t segment(const std::vector<W>& w, double t) {
  // Index i with w[i].t <= t < w[i + 1].t (callers handle the ends).
  auto it = std::upper_bound(w.begin(), w.end(), t, [](double v, const W& x) { return v < x.t; });
  return static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - w.begin()) - 1));
}

std::vector<double> number_array(const json& j, std::size_t n, const std::string& what) {
  if (!j.is_array() || (n > 0 && j.size() != n))
    throw std::invalid_argument(what + " must be an array of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const json& v : j) {
    if (!v.is_number()) throw std::invalid_argument(what + " must hold numbers");
    out.push_back(v.get<double>());
  }
  return out;
}

double number(const json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key) || !j.at(key).is_number())
    throw std::invalid_argument(where + ": '" + key + "' must be a number");
  return j.at(key).get<double>();
}

Grasp parse_grasp(const json& g, const std::string& where) {
  if (!g.is_object()) throw std::invalid_argument(where + " must be an object");
  Grasp out;
  if (!g.contains("type") || !g.at("type").is_string()) throw std::invalid_argument(where + ": 'type' must be a string");
  out.type = g.at("type").get<std::string>();
  if (!g.contains("wrist_trajectory") || !g.at("wrist_trajectory").is_array())
    throw std::invalid_argument(where + ": 'wrist_trajectory' must be an array");
  const json& wt = g.at("wrist_trajectory");
  for (std::size_t i = 0; i < wt.size(); ++i) {
    const std::string w = where + ".wrist_trajectory[" + std::to_string(i) + "]";
    WristWaypoint p;
    p.t = number(wt[i], "t", w);
    if (!wt[i].contains("position") || !wt[i].contains("quaternion"))
      throw std::invalid_argument(w + ": 'position' and 'quaternion' are required");
    const auto pos = number_array(wt[i].at("position"), 3, w + ".position");
    const auto q = number_array(wt[i].at("quaternion"), 4, w + ".quaternion");
    p.world_T_wrist.position = Eigen::Vector3d(pos[0], pos[1], pos[2]);
    Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
    const double norm = quat.norm();
    if (!std::isfinite(norm) || std::abs(norm - 1.0) > 1e-3)
      throw std::invalid_argument(w + ".quaternion has norm " + std::to_string(norm) + ", not 1");
    p.world_T_wrist.rotation = quat.normalized();
    out.wrist_trajectory.push_back(p);
  }
  if (!g.contains("motor") || !g.at("motor").is_array()) throw std::invalid_argument(where + ": 'motor' must be an array");
  const json& mt = g.at("motor");
  for (std::size_t i = 0; i < mt.size(); ++i) {
    const std::string w = where + ".motor[" + std::to_string(i) + "]";
    out.motor.push_back(MotorWaypoint{number(mt[i], "t", w), number(mt[i], "sigma", w)});
  }
  for (auto it = g.begin(); it != g.end(); ++it) {
    const std::string& key = it.key();
    if (key == "type" || key == "wrist_trajectory" || key == "motor") continue;
    if (key == "object" && it->is_string()) {
      out.object = it->get<std::string>();
    } else if (key == "score" && it->is_number()) {
      out.has_score = true;
      out.score = it->get<double>();
    } else if (key == "configuration") {
      const auto v = number_array(*it, 0, where + ".configuration");
      out.configuration = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
    } else if (key == "joint_names" && it->is_array()) {
      for (const json& n : *it) {
        if (!n.is_string()) throw std::invalid_argument(where + ".joint_names must hold strings");
        out.joint_names.push_back(n.get<std::string>());
      }
    } else if (key == "comment" && it->is_string()) {
      out.comment = it->get<std::string>();
    } else {
      out.extra.emplace_back(key, it->dump());
    }
  }
  out.validate();
  return out;
}

json pose_json(double t, const Pose& p) {
  return json{{"t", t},
              {"position", {p.position.x(), p.position.y(), p.position.z()}},
              {"quaternion", {p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()}}};
}

}  // namespace

const char* to_string(MotorProfile profile) {
  return profile == MotorProfile::kRecorded ? "recorded" : "after-arrival";
}

MotorProfile motor_profile_from_string(const std::string& name) {
  if (name == "recorded") return MotorProfile::kRecorded;
  if (name == "after-arrival") return MotorProfile::kCloseAfterArrival;
  throw std::invalid_argument("unknown motor profile '" + name + "' (recorded, after-arrival)");
}

Grasp with_wrist_error(Grasp grasp, const WristError& error) {
  grasp.validate();
  if (!error.shift.allFinite() || !error.rotation.allFinite())
    throw std::invalid_argument("with_wrist_error: the error must be finite");
  const Eigen::Vector3d p_e = grasp.wrist_trajectory.back().world_T_wrist.position;
  const double angle = error.rotation.norm();
  const Eigen::Quaterniond r =
      angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, error.rotation / angle)) : Eigen::Quaterniond::Identity();
  const Pose g = Pose(p_e + error.shift, r) * Pose(-p_e, Eigen::Quaterniond::Identity());
  for (WristWaypoint& w : grasp.wrist_trajectory) {
    w.world_T_wrist = g * w.world_T_wrist;
    w.world_T_wrist.rotation.normalize();
  }
  return grasp;
}

WristError random_wrist_error(double metres, double radians, Rng& rng) {
  if (!(metres >= 0) || !std::isfinite(metres) || !(radians >= 0) || !std::isfinite(radians))
    throw std::invalid_argument("random_wrist_error: sizes must be finite and >= 0");
  // Three normals drawn in a fixed order and stored z, y, x: the order the first version's
  // Vector3d(normal(), normal(), normal()) happened to get from GCC (argument evaluation order
  // is unspecified), kept so that the draws of the shipped results
  // (paper/results/experiments/wrist_error_*) stay the draws of every compiler.
  auto direction = [&rng] {
    for (;;) {
      Eigen::Vector3d v;
      v.z() = rng.normal();
      v.y() = rng.normal();
      v.x() = rng.normal();
      if (v.norm() > 1e-12) return Eigen::Vector3d(v.normalized());
    }
  };
  WristError e;
  e.shift = metres * direction();
  e.rotation = radians * direction();
  return e;
}

Grasp with_motor_profile(Grasp grasp, MotorProfile profile) {
  grasp.validate();
  if (profile == MotorProfile::kRecorded) return grasp;
  const Pose& last = grasp.wrist_trajectory.back().world_T_wrist;
  double arrival = grasp.wrist_trajectory.back().t;
  for (const WristWaypoint& w : grasp.wrist_trajectory)
    if ((w.world_T_wrist.position - last.position).norm() <= 1e-3 &&
        rotation_angle(w.world_T_wrist.rotation, last.rotation) <= 1e-2) {
      arrival = w.t;
      break;
    }
  const double end = grasp.motor.back().t, final_sigma = grasp.motor.back().sigma;
  for (MotorWaypoint& m : grasp.motor) {
    if (m.t < arrival || end <= arrival) {
      m.sigma = 0.0;
    } else {
      m.sigma = final_sigma * (m.t - arrival) / (end - arrival);
    }
  }
  grasp.motor.back().sigma = final_sigma;
  return grasp;
}

double Grasp::duration() const {
  double d = 0.0;
  if (!wrist_trajectory.empty()) d = std::max(d, wrist_trajectory.back().t);
  if (!motor.empty()) d = std::max(d, motor.back().t);
  return d;
}

Pose Grasp::wrist_at(double t) const {
  if (wrist_trajectory.empty()) throw std::invalid_argument("Grasp::wrist_at: empty wrist trajectory");
  if (!(t > wrist_trajectory.front().t)) return wrist_trajectory.front().world_T_wrist;
  if (t >= wrist_trajectory.back().t) return wrist_trajectory.back().world_T_wrist;
  const std::size_t i = segment(wrist_trajectory, t);
  const WristWaypoint& a = wrist_trajectory[i];
  const WristWaypoint& b = wrist_trajectory[i + 1];
  const double s = (t - a.t) / (b.t - a.t);
  return Pose((1.0 - s) * a.world_T_wrist.position + s * b.world_T_wrist.position,
              a.world_T_wrist.rotation.slerp(s, b.world_T_wrist.rotation).normalized());
}

double Grasp::motor_at(double t) const {
  if (motor.empty()) throw std::invalid_argument("Grasp::motor_at: empty motor trajectory");
  if (!(t > motor.front().t)) return motor.front().sigma;
  if (t >= motor.back().t) return motor.back().sigma;
  const std::size_t i = segment(motor, t);
  const double s = (t - motor[i].t) / (motor[i + 1].t - motor[i].t);
  return (1.0 - s) * motor[i].sigma + s * motor[i + 1].sigma;
}

void Grasp::validate() const {
  if (wrist_trajectory.empty()) throw std::invalid_argument("grasp '" + type + "': the wrist trajectory is empty");
  if (motor.empty()) throw std::invalid_argument("grasp '" + type + "': the motor trajectory is empty");
  for (std::size_t i = 0; i < wrist_trajectory.size(); ++i) {
    const WristWaypoint& w = wrist_trajectory[i];
    const std::string at = "wrist_trajectory[" + std::to_string(i) + "]";
    if (!std::isfinite(w.t) || w.t < 0.0) throw std::invalid_argument(at + ": t must be finite and >= 0");
    if (i > 0 && !(w.t > wrist_trajectory[i - 1].t)) throw std::invalid_argument(at + ": times must increase strictly");
    if (!w.world_T_wrist.position.allFinite()) throw std::invalid_argument(at + ": position is not finite");
    const double n = w.world_T_wrist.rotation.norm();
    if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-3) throw std::invalid_argument(at + ": quaternion is not unit");
  }
  for (std::size_t i = 0; i < motor.size(); ++i) {
    const MotorWaypoint& m = motor[i];
    const std::string at = "motor[" + std::to_string(i) + "]";
    if (!std::isfinite(m.t) || m.t < 0.0) throw std::invalid_argument(at + ": t must be finite and >= 0");
    if (i > 0 && !(m.t > motor[i - 1].t)) throw std::invalid_argument(at + ": times must increase strictly");
    if (!std::isfinite(m.sigma) || m.sigma < 0.0 || m.sigma > 1.0)
      throw std::invalid_argument(at + ": sigma must be in [0, 1], got " + std::to_string(m.sigma));
  }
  if (configuration.size() > 0 && !configuration.allFinite()) throw std::invalid_argument("configuration is not finite");
  if (!joint_names.empty() && static_cast<Eigen::Index>(joint_names.size()) != configuration.size())
    throw std::invalid_argument("joint_names has " + std::to_string(joint_names.size()) + " names for " +
                                std::to_string(configuration.size()) + " configuration values");
}

GraspPlan parse_grasp_plan(const std::string& json_text, const std::string& name) {
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::exception& e) {
    throw FileError(name, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw FileError(name, "a grasp plan must be a JSON object");
  if (!j.contains("format_version") || !j.at("format_version").is_number_integer())
    throw FileError(name, "'format_version' (integer) is missing");
  const int version = j.at("format_version").get<int>();
  if (version != kGraspPlanFormatVersion)
    throw FileError(name, "grasp plan format_version " + std::to_string(version) + " is not supported (this basin reads " +
                              std::to_string(kGraspPlanFormatVersion) + ")");
  if (!j.contains("grasps") || !j.at("grasps").is_array()) throw FileError(name, "'grasps' must be an array");
  GraspPlan plan;
  plan.format_version = version;
  const json& gs = j.at("grasps");
  for (std::size_t i = 0; i < gs.size(); ++i) {
    try {
      plan.grasps.push_back(parse_grasp(gs[i], "grasps[" + std::to_string(i) + "]"));
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      throw FileError(name, what.rfind("grasps[", 0) == 0 ? what : "grasps[" + std::to_string(i) + "]: " + what);
    } catch (const json::exception& e) {
      throw FileError(name, "grasps[" + std::to_string(i) + "]: " + e.what());
    }
  }
  return plan;
}

GraspPlan load_grasp_plan(const std::string& path) { return parse_grasp_plan(read_file(path), path); }

std::string grasp_plan_to_json(const GraspPlan& plan) {
  json gs = json::array();
  for (const Grasp& g : plan.grasps) {
    g.validate();
    json o;
    o["type"] = g.type;
    json wt = json::array();
    for (const WristWaypoint& w : g.wrist_trajectory) wt.push_back(pose_json(w.t, w.world_T_wrist));
    o["wrist_trajectory"] = wt;
    json mt = json::array();
    for (const MotorWaypoint& m : g.motor) mt.push_back(json{{"t", m.t}, {"sigma", m.sigma}});
    o["motor"] = mt;
    if (!g.object.empty()) o["object"] = g.object;
    if (g.has_score) o["score"] = g.score;
    if (g.configuration.size() > 0) o["configuration"] = std::vector<double>(g.configuration.data(), g.configuration.data() + g.configuration.size());
    if (!g.joint_names.empty()) o["joint_names"] = g.joint_names;
    if (!g.comment.empty()) o["comment"] = g.comment;
    for (const auto& [key, text] : g.extra) o[key] = json::parse(text);
    gs.push_back(o);
  }
  json j;
  j["format_version"] = kGraspPlanFormatVersion;
  j["grasps"] = gs;
  return j.dump(1) + "\n";
}

void save_grasp_plan(const std::string& path, const GraspPlan& plan) { write_file_atomic(path, grasp_plan_to_json(plan)); }

}  // namespace basin::sim

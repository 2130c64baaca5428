// Grasp plans: JSON I/O and trajectory interpolation. See grasp_plan.hpp.
#include "basin/formats/grasp_plan.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/formats/json_io.h"

namespace basin::formats {
namespace {

using formats::JsonReader;
using nlohmann::json;

template <typename W>
std::size_t segment(const std::vector<W>& w, double t) {
  // Index i with w[i].t <= t < w[i + 1].t (callers handle the ends).
  auto it = std::upper_bound(w.begin(), w.end(), t, [](double v, const W& x) { return v < x.t; });
  return static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - w.begin()) - 1));
}

Grasp parse_grasp(const JsonReader& r, const json& g, const std::string& where) {
  if (!g.is_object()) r.fail(where, "expected an object");
  Grasp out;
  out.type = r.text(g, "type", where);
  const json& wt = r.array(g, "wrist_trajectory", where);
  for (std::size_t i = 0; i < wt.size(); ++i) {
    const std::string w = where + ".wrist_trajectory[" + std::to_string(i) + "]";
    WristWaypoint p;
    p.t = r.number(wt[i], "t", w);
    p.world_T_wrist.position = r.vector(r.at(wt[i], "position", w), w + ".position", 3);
    p.world_T_wrist.rotation = r.quaternion(r.at(wt[i], "quaternion", w), w + ".quaternion", 1e-3).normalized();
    out.wrist_trajectory.push_back(p);
  }
  const json& mt = r.array(g, "motor", where);
  for (std::size_t i = 0; i < mt.size(); ++i) {
    const std::string w = where + ".motor[" + std::to_string(i) + "]";
    out.motor.push_back(MotorWaypoint{r.number(mt[i], "t", w), r.number(mt[i], "sigma", w)});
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
      out.configuration = r.numbers(*it, where + ".configuration");
    } else if (key == "joint_names" && it->is_array()) {
      for (const json& n : *it) out.joint_names.push_back(r.text(n, where + ".joint_names"));
    } else if (key == "comment" && it->is_string()) {
      out.comment = it->get<std::string>();
    } else {
      out.extra.emplace_back(key, it->dump());
    }
  }
  try {
    out.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(where, e.what());
  }
  return out;
}

json waypoint_json(double t, const Pose& p) {
  json w = formats::position_quaternion_json(p);
  w["t"] = t;
  return w;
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
  const JsonReader r(name);
  const json j = r.parse(json_text);
  r.check_format_version(j, kGraspPlanFormatVersion, "grasp plan");
  const json& gs = r.array(j, "grasps", "");
  GraspPlan plan;
  plan.format_version = kGraspPlanFormatVersion;
  for (std::size_t i = 0; i < gs.size(); ++i) {
    const std::string where = "grasps[" + std::to_string(i) + "]";
    try {
      plan.grasps.push_back(parse_grasp(r, gs[i], where));
    } catch (const json::exception& e) {
      r.fail(where, e.what());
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
    for (const WristWaypoint& w : g.wrist_trajectory) wt.push_back(waypoint_json(w.t, w.world_T_wrist));
    o["wrist_trajectory"] = wt;
    json mt = json::array();
    for (const MotorWaypoint& m : g.motor) mt.push_back(json{{"t", m.t}, {"sigma", m.sigma}});
    o["motor"] = mt;
    if (!g.object.empty()) o["object"] = g.object;
    if (g.has_score) o["score"] = g.score;
    if (g.configuration.size() > 0) o["configuration"] = formats::vector_json(g.configuration);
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

}  // namespace basin::formats

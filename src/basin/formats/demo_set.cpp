// The demonstration set's file format. See demo_set.hpp.
#include "basin/formats/demo_set.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/formats/json_io.h"

namespace basin::formats {
namespace {

using formats::JsonReader;
using nlohmann::json;

// To a multiple of `unit` (a power of ten ≤ 1), as the nearest double to that decimal:
// dividing by the integer 1/unit (exact) instead of multiplying by `unit` (inexact) keeps
// the file's numbers short ("0.0104", not "0.010400000000000001").
double round_to(double v, double unit) {
  const double scale = std::round(1.0 / unit);
  return std::round(v * scale) / scale;
}

json pose7(const Pose& p) {
  const Pose n = p.normalized();
  return json::array({round_to(n.position.x(), 1e-5), round_to(n.position.y(), 1e-5), round_to(n.position.z(), 1e-5),
                      round_to(n.rotation.w(), 1e-6), round_to(n.rotation.x(), 1e-6), round_to(n.rotation.y(), 1e-6),
                      round_to(n.rotation.z(), 1e-6)});
}

json rounded_vector_json(const Eigen::VectorXd& v, double unit) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(round_to(v[i], unit));
  return a;
}

// Poses are stored rounded (the header comment): their quaternions are renormalised.
Pose stored_pose(const JsonReader& r, const json& v, const std::string& where) {
  const Pose p = r.pose(v, where, 1e-3);
  return Pose(p.position, p.rotation.normalized());
}

}  // namespace

std::vector<const DemoExample*> DemoSet::of_type(const std::string& type) const {
  std::vector<const DemoExample*> out;
  for (const DemoExample& e : examples)
    if (e.type == type) out.push_back(&e);
  return out;
}

const DemoCloud* DemoSet::cloud_of(const std::string& object) const {
  for (const DemoCloud& c : clouds)
    if (c.object == object) return &c;
  return nullptr;
}

std::string demo_set_to_json(const DemoSet& set) {
  json j;
  j["format_version"] = kDemoSetFormatVersion;
  j["generator"] = set.generator;
  j["seed"] = set.seed;
  j["hand"] = set.hand;
  j["joint_names"] = set.joint_names;
  j["link_names"] = set.link_names;
  json clouds = json::object();
  for (const DemoCloud& c : set.clouds) clouds[c.object] = json{{"files", c.files}, {"voxel_m", c.voxel_m}};
  j["clouds"] = clouds;
  json examples = json::array();
  for (const DemoExample& e : set.examples) {
    json x;
    x["type"] = e.type;
    x["index"] = e.index;
    x["object"] = e.object;
    x["object_rest_pose"] = pose7(e.world_T_object_rest);
    x["object_pose"] = pose7(e.world_T_object);
    x["wrist_pose"] = pose7(e.world_T_wrist);
    x["object_T_wrist"] = pose7(e.object_T_wrist);
    x["configuration"] = rounded_vector_json(e.configuration, 1e-4);
    x["motor"] = round_to(e.motor, 1e-4);
    json c = json::object();
    for (const auto& [name, n] : e.contacts) c[name] = n;
    x["contacts"] = c;
    x["tried"] = e.tried;
    json bundle = json::array();
    for (const DemoTrajectory& t : e.bundle) {
      json tj;
      json ts = json::array(), w = json::array(), f = json::array(), q = json::array(), m = json::array();
      for (std::size_t i = 0; i < t.size(); ++i) {
        ts.push_back(round_to(t.t[i], 1e-4));
        w.push_back(pose7(t.world_T_wrist[i]));
        f.push_back(pose7(t.final_T_wrist[i]));
        q.push_back(rounded_vector_json(t.configuration[i], 1e-4));
        m.push_back(round_to(t.motor[i], 1e-4));
      }
      tj["t"] = ts;
      tj["world_T_wrist"] = w;
      tj["final_T_wrist"] = f;
      tj["configuration"] = q;
      tj["motor"] = m;
      tj["displacement_m"] = round_to(t.displacement_m, 1e-5);
      tj["rotation_deg"] = round_to(t.rotation_deg, 1e-3);
      bundle.push_back(tj);
    }
    x["bundle"] = bundle;
    examples.push_back(x);
  }
  j["examples"] = examples;
  return j.dump() + "\n";
}

void save_demo_set(const std::string& path, const DemoSet& set) { write_file_atomic(path, demo_set_to_json(set)); }

namespace {

// The set's header: generator, seed, hand, joint and link names.
void read_names(const JsonReader& r, const json& j, DemoSet& set) {
  if (j.contains("generator") && j.at("generator").is_string()) set.generator = j.at("generator").get<std::string>();
  if (j.contains("seed") && j.at("seed").is_number_unsigned()) set.seed = j.at("seed").get<std::uint64_t>();
  set.hand = r.text(j, "hand", "");
  const json& names = r.array(j, "joint_names", "");
  if (names.empty()) r.fail("joint_names", "expected a non-empty array");
  for (const json& n : names) set.joint_names.push_back(r.text(n, "joint_names"));
  if (j.contains("link_names"))
    for (const json& n : r.array(j, "link_names", "")) set.link_names.push_back(r.text(n, "link_names"));
}

// "clouds": per object, its files and voxel size.
void read_clouds(const JsonReader& r, const json& cs, DemoSet& set) {
  if (!cs.is_object()) r.fail("clouds", "expected an object");
  for (auto it = cs.begin(); it != cs.end(); ++it) {
    const std::string where = "clouds." + it.key();
    DemoCloud c;
    c.object = it.key();
    const json& files = r.array(*it, "files", where);
    if (files.empty()) r.fail(where + ".files", "expected a non-empty array of file names");
    for (const json& f : files) c.files.push_back(r.text(f, where + ".files"));
    if (it->contains("voxel_m")) c.voxel_m = r.number(*it, "voxel_m", where);
    set.clouds.push_back(c);
  }
}

// One trajectory of a bundle, at `wb`; configurations of d values.
DemoTrajectory read_trajectory(const JsonReader& r, const json& tj, const std::string& wb, std::size_t d) {
  DemoTrajectory t;
  const json& ts = r.array(tj, "t", wb);
  if (ts.empty()) r.fail(wb + ".t", "expected a non-empty array");
  const std::size_t n = ts.size();
  for (std::size_t k = 0; k < n; ++k) t.t.push_back(r.number(ts[k], wb + ".t[" + std::to_string(k) + "]"));
  for (std::size_t k = 1; k < n; ++k)
    if (!(t.t[k] > t.t[k - 1])) r.fail(wb + ".t", "times must increase strictly");
  const json& wt = r.array(tj, "world_T_wrist", wb, n);
  const json& ft = r.array(tj, "final_T_wrist", wb, n);
  const json& qt = r.array(tj, "configuration", wb, n);
  const json& mt = r.array(tj, "motor", wb, n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::string at = "[" + std::to_string(k) + "]";
    t.world_T_wrist.push_back(stored_pose(r, wt[k], wb + ".world_T_wrist" + at));
    t.final_T_wrist.push_back(stored_pose(r, ft[k], wb + ".final_T_wrist" + at));
    t.configuration.push_back(r.vector(qt[k], wb + ".configuration" + at, d));
    t.motor.push_back(r.number(mt[k], wb + ".motor" + at));
  }
  if (tj.contains("displacement_m")) t.displacement_m = r.number(tj, "displacement_m", wb);
  if (tj.contains("rotation_deg")) t.rotation_deg = r.number(tj, "rotation_deg", wb);
  return t;
}

// One example, at `w`: its grasp, contacts and bundle; configurations of d values.
DemoExample read_example(const JsonReader& r, const json& x, const std::string& w, std::size_t d) {
  DemoExample e;
  e.type = r.text(x, "type", w);
  e.index = static_cast<int>(r.number(x, "index", w));
  e.object = r.text(x, "object", w);
  e.world_T_object_rest = stored_pose(r, r.at(x, "object_rest_pose", w), w + ".object_rest_pose");
  e.world_T_object = stored_pose(r, r.at(x, "object_pose", w), w + ".object_pose");
  e.world_T_wrist = stored_pose(r, r.at(x, "wrist_pose", w), w + ".wrist_pose");
  e.object_T_wrist = stored_pose(r, r.at(x, "object_T_wrist", w), w + ".object_T_wrist");
  e.configuration = r.vector(r.at(x, "configuration", w), w + ".configuration", d);
  e.motor = r.number(x, "motor", w);
  const json& c = r.at(x, "contacts", w);
  if (!c.is_object()) r.fail(w + ".contacts", "expected an object");
  for (auto it = c.begin(); it != c.end(); ++it)
    e.contacts.emplace_back(it.key(), static_cast<int>(r.number(*it, w + ".contacts." + it.key())));
  if (x.contains("tried")) e.tried = static_cast<int>(r.number(x, "tried", w));
  const json& bundle = r.array(x, "bundle", w);
  for (std::size_t b = 0; b < bundle.size(); ++b)
    e.bundle.push_back(read_trajectory(r, bundle[b], w + ".bundle[" + std::to_string(b) + "]", d));
  return e;
}

}  // namespace

DemoSet load_demo_set(const std::string& path) {
  const JsonReader r(path);
  const json j = r.parse(read_file(path));
  r.check_format_version(j, kDemoSetFormatVersion, "demonstration set");
  DemoSet set;
  try {
    read_names(r, j, set);
    const std::size_t d = set.joint_names.size();
    if (j.contains("clouds")) read_clouds(r, j.at("clouds"), set);
    const json& examples = r.array(j, "examples", "");
    for (std::size_t i = 0; i < examples.size(); ++i)
      set.examples.push_back(read_example(r, examples[i], "examples[" + std::to_string(i) + "]", d));
  } catch (const json::exception& e) {
    throw FileError(path, std::string("malformed demonstration set: ") + e.what());
  }
  return set;
}

}  // namespace basin::formats

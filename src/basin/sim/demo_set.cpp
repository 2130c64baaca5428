// The demonstration set's file format. See demo_set.hpp.
#include "basin/sim/demo_set.hpp"

#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"

namespace basin::sim {
namespace {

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

json vector_json(const Eigen::VectorXd& v, double unit) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(round_to(v[i], unit));
  return a;
}

struct Reader {
  const std::string& file;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const { throw FileError(file, where + ": " + what); }

  const json& field(const json& o, const char* key, const std::string& where) const {
    if (!o.is_object() || !o.contains(key)) fail(where, std::string("'") + key + "' is missing");
    return o.at(key);
  }
  double number(const json& v, const std::string& where) const {
    if (!v.is_number()) fail(where, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(where, "must be finite");
    return d;
  }
  std::string string(const json& v, const std::string& where) const {
    if (!v.is_string()) fail(where, "must be a string");
    return v.get<std::string>();
  }
  Pose pose(const json& v, const std::string& where) const {
    if (!v.is_array() || v.size() != 7) fail(where, "a pose must be 7 numbers [x, y, z, qw, qx, qy, qz]");
    double a[7];
    for (int i = 0; i < 7; ++i) a[i] = number(v[static_cast<std::size_t>(i)], where);
    const Eigen::Quaterniond q(a[3], a[4], a[5], a[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3) fail(where, "quaternion of norm " + std::to_string(q.norm()) + ", not 1");
    return Pose(Eigen::Vector3d(a[0], a[1], a[2]), q.normalized());
  }
  Eigen::VectorXd vector(const json& v, std::size_t n, const std::string& where) const {
    if (!v.is_array() || v.size() != n) fail(where, "must be an array of " + std::to_string(n) + " numbers");
    Eigen::VectorXd out(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) out[static_cast<Eigen::Index>(i)] = number(v[i], where);
    return out;
  }
};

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
    x["configuration"] = vector_json(e.configuration, 1e-4);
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
        q.push_back(vector_json(t.configuration[i], 1e-4));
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

DemoSet load_demo_set(const std::string& path) {
  const std::string text = read_file(path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw FileError(path, std::string("not valid JSON: ") + e.what());
  }
  const Reader r{path};
  if (!j.is_object()) r.fail("top level", "a demonstration set must be a JSON object");
  const json& version = r.field(j, "format_version", "top level");
  if (!version.is_number_integer()) r.fail("format_version", "must be an integer");
  if (version.get<int>() != kDemoSetFormatVersion)
    throw FileError(path, "demonstration set format_version " + std::to_string(version.get<int>()) +
                              " is not supported (this basin reads " + std::to_string(kDemoSetFormatVersion) + ")");
  DemoSet set;
  try {
    if (j.contains("generator") && j.at("generator").is_string()) set.generator = j.at("generator").get<std::string>();
    if (j.contains("seed") && j.at("seed").is_number_unsigned()) set.seed = j.at("seed").get<std::uint64_t>();
    set.hand = r.string(r.field(j, "hand", "top level"), "hand");
    const json& names = r.field(j, "joint_names", "top level");
    if (!names.is_array() || names.empty()) r.fail("joint_names", "must be a non-empty array");
    for (const json& n : names) set.joint_names.push_back(r.string(n, "joint_names"));
    const std::size_t d = set.joint_names.size();
    if (j.contains("link_names"))
      for (const json& n : j.at("link_names")) set.link_names.push_back(r.string(n, "link_names"));
    if (j.contains("clouds")) {
      const json& cs = j.at("clouds");
      if (!cs.is_object()) r.fail("clouds", "must be an object");
      for (auto it = cs.begin(); it != cs.end(); ++it) {
        const std::string where = "clouds." + it.key();
        DemoCloud c;
        c.object = it.key();
        const json& files = r.field(*it, "files", where);
        if (!files.is_array() || files.empty()) r.fail(where + ".files", "must be a non-empty array of file names");
        for (const json& f : files) c.files.push_back(r.string(f, where + ".files"));
        if (it->contains("voxel_m")) c.voxel_m = r.number(it->at("voxel_m"), where + ".voxel_m");
        set.clouds.push_back(c);
      }
    }
    const json& examples = r.field(j, "examples", "top level");
    if (!examples.is_array()) r.fail("examples", "must be an array");
    for (std::size_t i = 0; i < examples.size(); ++i) {
      const json& x = examples[i];
      const std::string w = "examples[" + std::to_string(i) + "]";
      DemoExample e;
      e.type = r.string(r.field(x, "type", w), w + ".type");
      e.index = static_cast<int>(r.number(r.field(x, "index", w), w + ".index"));
      e.object = r.string(r.field(x, "object", w), w + ".object");
      e.world_T_object_rest = r.pose(r.field(x, "object_rest_pose", w), w + ".object_rest_pose");
      e.world_T_object = r.pose(r.field(x, "object_pose", w), w + ".object_pose");
      e.world_T_wrist = r.pose(r.field(x, "wrist_pose", w), w + ".wrist_pose");
      e.object_T_wrist = r.pose(r.field(x, "object_T_wrist", w), w + ".object_T_wrist");
      e.configuration = r.vector(r.field(x, "configuration", w), d, w + ".configuration");
      e.motor = r.number(r.field(x, "motor", w), w + ".motor");
      const json& c = r.field(x, "contacts", w);
      if (!c.is_object()) r.fail(w + ".contacts", "must be an object");
      for (auto it = c.begin(); it != c.end(); ++it)
        e.contacts.emplace_back(it.key(), static_cast<int>(r.number(*it, w + ".contacts." + it.key())));
      if (x.contains("tried")) e.tried = static_cast<int>(r.number(x.at("tried"), w + ".tried"));
      const json& bundle = r.field(x, "bundle", w);
      if (!bundle.is_array()) r.fail(w + ".bundle", "must be an array");
      for (std::size_t b = 0; b < bundle.size(); ++b) {
        const json& tj = bundle[b];
        const std::string wb = w + ".bundle[" + std::to_string(b) + "]";
        DemoTrajectory t;
        const json& ts = r.field(tj, "t", wb);
        if (!ts.is_array() || ts.empty()) r.fail(wb + ".t", "must be a non-empty array");
        const std::size_t n = ts.size();
        for (const json& v : ts) t.t.push_back(r.number(v, wb + ".t"));
        for (std::size_t k = 1; k < n; ++k)
          if (!(t.t[k] > t.t[k - 1])) r.fail(wb + ".t", "times must increase strictly");
        auto rows = [&](const char* key) -> const json& {
          const json& a = r.field(tj, key, wb);
          if (!a.is_array() || a.size() != n) r.fail(wb + "." + key, "must hold " + std::to_string(n) + " rows like t");
          return a;
        };
        const json& wt = rows("world_T_wrist");
        const json& ft = rows("final_T_wrist");
        const json& qt = rows("configuration");
        const json& mt = rows("motor");
        for (std::size_t k = 0; k < n; ++k) {
          t.world_T_wrist.push_back(r.pose(wt[k], wb + ".world_T_wrist"));
          t.final_T_wrist.push_back(r.pose(ft[k], wb + ".final_T_wrist"));
          t.configuration.push_back(r.vector(qt[k], d, wb + ".configuration"));
          t.motor.push_back(r.number(mt[k], wb + ".motor"));
        }
        if (tj.contains("displacement_m")) t.displacement_m = r.number(tj.at("displacement_m"), wb + ".displacement_m");
        if (tj.contains("rotation_deg")) t.rotation_deg = r.number(tj.at("rotation_deg"), wb + ".rotation_deg");
        e.bundle.push_back(std::move(t));
      }
      set.examples.push_back(std::move(e));
    }
  } catch (const json::exception& e) {
    throw FileError(path, std::string("malformed demonstration set: ") + e.what());
  }
  return set;
}

}  // namespace basin::sim

#include "basin/eval/scene.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "basin/hand/kinematics.hpp"

namespace basin::eval {

void SceneOptions::validate() const {
  if (max_cloud_points < 1) throw std::invalid_argument("scene: max_cloud_points must be >= 1");
  if (hand_segments < 3) throw std::invalid_argument("scene: hand_segments must be >= 3, got " + std::to_string(hand_segments));
  if (max_object_triangles < 1) throw std::invalid_argument("scene: max_object_triangles must be >= 1");
}

std::vector<std::size_t> subsample_indices(std::size_t n, std::size_t max) {
  if (max < 1) throw std::invalid_argument("subsample_indices: max must be >= 1");
  std::vector<std::size_t> idx;
  const std::size_t m = std::min(n, max);
  idx.reserve(m);
  for (std::size_t i = 0; i < m; ++i)
    idx.push_back(n <= max ? i : i * n / max);
  return idx;
}

cloud::TriangleMesh simplify_mesh(const cloud::TriangleMesh& mesh, std::size_t max_triangles) {
  if (max_triangles < 1) throw std::invalid_argument("simplify_mesh: max_triangles must be >= 1");
  if (mesh.triangles.size() <= max_triangles || mesh.vertices.empty()) return mesh;
  const Eigen::Vector3d lo = mesh.min_corner();
  const double extent = (mesh.max_corner() - lo).maxCoeff();
  for (double cell = 0.002;; cell *= 2.0) {
    std::map<std::array<long, 3>, int> cells;
    std::vector<Eigen::Vector3d> sum;
    std::vector<int> count;
    std::vector<int> remap(mesh.vertices.size());
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      const Eigen::Vector3d c = (mesh.vertices[v] - lo) / cell;
      const std::array<long, 3> key{static_cast<long>(std::floor(c.x())), static_cast<long>(std::floor(c.y())),
                                    static_cast<long>(std::floor(c.z()))};
      auto [it, inserted] = cells.emplace(key, static_cast<int>(sum.size()));
      if (inserted) {
        sum.push_back(Eigen::Vector3d::Zero());
        count.push_back(0);
      }
      sum[static_cast<std::size_t>(it->second)] += mesh.vertices[v];
      ++count[static_cast<std::size_t>(it->second)];
      remap[v] = it->second;
    }
    cloud::TriangleMesh out;
    std::set<std::array<int, 3>> seen;
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const int a = remap[static_cast<std::size_t>(t.x())], b = remap[static_cast<std::size_t>(t.y())],
                c = remap[static_cast<std::size_t>(t.z())];
      if (a == b || b == c || a == c) continue;
      std::array<int, 3> key{a, b, c};
      std::sort(key.begin(), key.end());
      if (!seen.insert(key).second) continue;
      out.triangles.emplace_back(a, b, c);
    }
    if (out.triangles.size() <= max_triangles || cell > extent) {
      // Keep only the vertices triangles use, in order of first use.
      std::vector<int> used(sum.size(), -1);
      for (Eigen::Vector3i& t : out.triangles)
        for (int k = 0; k < 3; ++k) {
          int& u = used[static_cast<std::size_t>(t[k])];
          if (u < 0) {
            u = static_cast<int>(out.vertices.size());
            out.vertices.push_back(sum[static_cast<std::size_t>(t[k])] / count[static_cast<std::size_t>(t[k])]);
          }
          t[k] = u;
        }
      return out;
    }
  }
}

namespace {

hand::HandMesh posed_mesh(const hand::HandModel& hand, const Pose& world_T_wrist, const Eigen::VectorXd& q, int segments) {
  hand::HandData data(hand);
  hand::forward_kinematics(hand, data, world_T_wrist, q);
  return hand::collision_mesh(hand, data, segments);
}

}  // namespace

Scene make_scene(const hand::HandModel& hand, const TrialRecord& record, const TrialDetail& detail, std::uint64_t seed,
                 const SceneOptions& options) {
  options.validate();
  Scene s;
  s.object = record.object;
  s.placement = record.placement;
  s.seed = seed;
  s.planner = detail.planner;
  s.camera_position = detail.camera.position();
  s.camera_target = detail.camera.target;
  s.camera_fov_y_deg = detail.camera.fov_y_deg;
  s.camera_width = detail.camera.width;
  s.camera_height = detail.camera.height;
  s.cloud_points_total = detail.cloud.points.size();
  s.cloud_indices = subsample_indices(detail.cloud.points.size(), options.max_cloud_points);
  s.cloud.reserve(s.cloud_indices.size());
  for (std::size_t i : s.cloud_indices) s.cloud.push_back(detail.cloud.points[i]);
  s.world_T_object_rest = detail.placed.table_T_object;
  if (!detail.placed.mesh.triangles.empty())
    s.object_mesh = simplify_mesh(objects::world_mesh(detail.placed), options.max_object_triangles);
  s.grasp_type = record.grasp_type;
  s.example = record.example;
  s.likelihood = record.likelihood;
  s.success_lift = record.success_lift;
  s.success_strict = record.success_strict;
  s.displacement_m = record.displacement_m;
  s.rotation_deg = record.rotation_deg;
  s.held = record.held;
  s.reason = record.reason;
  s.executed = detail.executed;
  if (!detail.executed) return s;
  s.predicted_world_T_wrist = detail.world_T_wrist;
  s.predicted_configuration = hand.clamp(detail.configuration);
  s.predicted_hand = posed_mesh(hand, s.predicted_world_T_wrist, s.predicted_configuration, options.hand_segments);
  const sim::TrialResult& t = detail.trial;
  if (t.equilibrium.valid) {
    s.simulated_state = "equilibrium";
    s.simulated_world_T_wrist = t.equilibrium.world_T_wrist;
    s.simulated_configuration = hand.clamp(t.equilibrium.configuration);
    s.simulated_world_T_object = t.equilibrium.world_T_object;
  } else if (!t.trajectory.empty()) {
    s.simulated_state = "last state";
    s.simulated_world_T_wrist = t.trajectory.back().world_T_wrist;
    s.simulated_configuration = hand.clamp(t.trajectory.back().configuration);
    s.simulated_world_T_object = t.trajectory.back().world_T_object;
  }
  if (!s.simulated_state.empty())
    s.simulated_hand = posed_mesh(hand, s.simulated_world_T_wrist, s.simulated_configuration, options.hand_segments);
  return s;
}

namespace {

using Json = nlohmann::ordered_json;  // the members in the order the format lists them

/// A number rounded to `digits` decimals: the double nearest the rounded decimal, an integer
/// when it is whole, null when it is not finite.
Json rounded(double x, int digits = 4) {
  if (!std::isfinite(x)) return nullptr;
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  const double r = std::strtod(b, nullptr);
  if (r == std::floor(r) && std::abs(r) < 9e15) return static_cast<std::int64_t>(r);  // also -0 → 0
  return r;
}

Json vec3(const Eigen::Vector3d& v) { return Json::array({rounded(v.x()), rounded(v.y()), rounded(v.z())}); }

Json pose7(const Pose& p) {
  const Eigen::Quaterniond& q = p.rotation;
  return Json::array({rounded(p.position.x(), 6), rounded(p.position.y(), 6), rounded(p.position.z(), 6),
                      rounded(q.w(), 6), rounded(q.x(), 6), rounded(q.y(), 6), rounded(q.z(), 6)});
}

Json values(const Eigen::VectorXd& v) {
  Json o = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) o.push_back(rounded(v[i], 6));
  return o;
}

Json points(const std::vector<Eigen::Vector3d>& pts) {  // flat: x0, y0, z0, x1, ...
  Json o = Json::array();
  for (const Eigen::Vector3d& p : pts)
    for (int k = 0; k < 3; ++k) o.push_back(rounded(p[k]));
  return o;
}

Json triangles(const std::vector<Eigen::Vector3i>& tris) {  // flat
  Json o = Json::array();
  for (const Eigen::Vector3i& t : tris)
    for (int k = 0; k < 3; ++k) o.push_back(t[k]);
  return o;
}

Json hand_mesh(const hand::HandMesh& m) {
  return {{"vertices", points(m.vertices)}, {"triangles", triangles(m.triangles)}, {"triangle_link", m.triangle_link}};
}

Json grasp_json(const Scene& s) {
  if (!s.executed) return nullptr;
  return {{"type", s.grasp_type},
          {"example", s.example},
          {"likelihood", rounded(s.likelihood, 6)},
          {"world_T_wrist", pose7(s.predicted_world_T_wrist)},
          {"configuration", values(s.predicted_configuration)},
          {"hand_mesh", hand_mesh(s.predicted_hand)}};
}

Json simulated_json(const Scene& s) {
  if (s.simulated_state.empty()) return nullptr;
  return {{"state", s.simulated_state},
          {"world_T_wrist", pose7(s.simulated_world_T_wrist)},
          {"configuration", values(s.simulated_configuration)},
          {"world_T_object", pose7(s.simulated_world_T_object)},
          {"hand_mesh", hand_mesh(s.simulated_hand)}};
}

}  // namespace

std::string scene_json(const Scene& s, const hand::HandModel& hand) {
  Json j;
  j["format_version"] = 1;
  j["object"] = s.object;
  j["placement"] = s.placement;
  j["seed"] = s.seed;
  j["planner"] = s.planner;
  j["camera"] = {{"position", vec3(s.camera_position)},
                 {"target", vec3(s.camera_target)},
                 {"fov_y_deg", rounded(s.camera_fov_y_deg, 6)},
                 {"width", s.camera_width},
                 {"height", s.camera_height}};
  j["cloud"] = {{"points_total", s.cloud_points_total}, {"points", points(s.cloud)}};
  j["object_mesh"] = {{"world_T_object", pose7(s.world_T_object_rest)},
                      {"vertices", points(s.object_mesh.vertices)},
                      {"triangles", triangles(s.object_mesh.triangles)}};
  j["grasp"] = grasp_json(s);
  j["simulated"] = simulated_json(s);
  j["verdict"] = {{"success_lift", s.success_lift},
                  {"success_strict", s.success_strict},
                  {"displacement_m", rounded(s.displacement_m, 6)},
                  {"rotation_deg", rounded(s.rotation_deg, 4)},
                  {"held", s.held},
                  {"reason", s.reason}};
  Json links = Json::array();
  for (int l = 0; l < hand.num_links(); ++l) links.push_back(hand.link(l).name);
  j["link_names"] = links;
  return j.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string scene_file_name(const std::string& object, int placement) {
  std::string name = object;
  const std::size_t slash = name.find_last_of("/\\");
  if (slash != std::string::npos) name = name.substr(slash + 1);
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  if (name.empty()) name = "object";
  return name + "__p" + std::to_string(placement) + ".json";
}

}  // namespace basin::eval

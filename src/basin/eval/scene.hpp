// basin/eval/scene.hpp — pictures of the trials: what one trial saw and did, picture-ready.
//
// When asked (a TrialDetail out-parameter of run_placement, or an observer for evaluate), a
// trial also hands back what it saw and did: the placed object, the camera, the cloud, the
// executed plan with its predicted equilibrium (wrist pose, configuration) and the simulated
// result, including its first and last simulated states. make_scene turns that into a small
// picture-ready Scene (cloud subsampled evenly to <= 3 000 points, the posed hand collision
// meshes of the prediction and of the simulated equilibrium, the object mesh simplified by
// vertex clustering), scene_json writes it (format below) for paper/scripts/render-grasps.
// Asking for the detail changes no result: the record, and records_csv, are the same bit for
// bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/cloud/mesh.hpp"
#include "basin/core/pose.hpp"
#include "basin/eval/experiment.hpp"
#include "basin/hand/geometry.hpp"
#include "basin/hand/hand_model.hpp"

namespace basin::eval {

struct SceneOptions {
  std::size_t max_cloud_points = 3000;     ///< the cloud is subsampled evenly to at most this
  int hand_segments = 10;                  ///< hand::collision_mesh's divisions of round shapes
  std::size_t max_object_triangles = 1500; ///< the object mesh is simplified to at most this
  void validate() const;
};

/// A picture-ready trial, world frame throughout (metres).
struct Scene {
  std::string object;
  int placement = 0;
  std::uint64_t seed = 0;
  std::string planner;                  ///< "inference", "random"
  Eigen::Vector3d camera_position = Eigen::Vector3d::Zero();
  Eigen::Vector3d camera_target = Eigen::Vector3d::Zero();
  double camera_fov_y_deg = 45.0;
  int camera_width = 320, camera_height = 240;
  std::size_t cloud_points_total = 0;
  std::vector<std::size_t> cloud_indices;   ///< subsample_indices of the cloud
  std::vector<Eigen::Vector3d> cloud;       ///< cloud.points[cloud_indices[i]]
  Pose world_T_object_rest;                 ///< the placed object's pose (placed.table_T_object)
  cloud::TriangleMesh object_mesh;          ///< simplified, at the rest pose
  bool executed = false;
  std::string grasp_type;
  int example = -1;
  double likelihood = 0.0;
  Pose predicted_world_T_wrist;
  Eigen::VectorXd predicted_configuration;  ///< clamped into the joint limits
  hand::HandMesh predicted_hand;            ///< collision_mesh at the two above
  /// "equilibrium" (the trial's equilibrium state), "last state" (the trial ended before
  /// it: its last simulated state) or "" (no simulated state).
  std::string simulated_state;
  Pose simulated_world_T_wrist;
  Eigen::VectorXd simulated_configuration;
  Pose simulated_world_T_object;
  hand::HandMesh simulated_hand;
  // the verdict
  bool success_lift = false, success_strict = false;
  double displacement_m = 0.0, rotation_deg = 0.0;
  bool held = false;  ///< the trial's held diagnostic (not a verdict)
  std::string reason;
};

/// Indices of an even subsample of n items: all of them when n <= max, else
/// floor(i·n/max) for i = 0..max−1 (increasing, distinct, deterministic). max ≥ 1.
std::vector<std::size_t> subsample_indices(std::size_t n, std::size_t max);

/// Vertex clustering on a cubic grid: the cell doubles from 2 mm until at most
/// max_triangles non-degenerate, distinct triangles remain; each cell's vertex is the mean
/// of its vertices. Deterministic. The mesh itself when it is small enough already.
cloud::TriangleMesh simplify_mesh(const cloud::TriangleMesh& mesh, std::size_t max_triangles);

/// The scene of one trial (see the header comment).
Scene make_scene(const hand::HandModel& hand, const TrialRecord& record, const TrialDetail& detail, std::uint64_t seed,
                 const SceneOptions& options = {});

/// The scene as JSON (format_version 1) on one line, points and vertices rounded to 0.1 mm,
/// poses, configurations, the likelihood and the displacement to 1e-6, non-finite numbers as
/// null (each number is the double nearest its rounded decimal, a whole one an integer;
/// nlohmann::json writes it in a form that reads back as that double: the decimal itself but
/// for a rare few that take up to 17 digits, magnitudes below 1e-4 in exponent form):
///   {"format_version": 1, "object", "placement", "seed", "planner",
///    "camera": {"position": [x,y,z], "target": [x,y,z], "fov_y_deg", "width", "height"},
///    "cloud": {"points_total": N, "points": [x0,y0,z0, x1,...]},          // flat
///    "object_mesh": {"world_T_object": [x,y,z,qw,qx,qy,qz], "vertices": [flat], "triangles": [flat]},
///    "grasp": null | {"type", "example", "likelihood", "world_T_wrist": [..7], "configuration": [..D],
///                     "hand_mesh": {"vertices": [flat], "triangles": [flat], "triangle_link": [..]}},
///    "simulated": null | {"state": "equilibrium" | "last state", "world_T_wrist", "configuration",
///                         "world_T_object", "hand_mesh"},
///    "verdict": {"success_lift", "success_strict", "displacement_m", "rotation_deg", "held", "reason"}
///               (held: the trial's diagnostic beside the verdicts, sim/trial.hpp),
///    "link_names": [...]}
std::string scene_json(const Scene& scene, const hand::HandModel& hand);

/// "<object>__p<placement>.json", the object's name reduced to [A-Za-z0-9_.-] (its file
/// name only, when it is a path).
std::string scene_file_name(const std::string& object, int placement);

}  // namespace basin::eval

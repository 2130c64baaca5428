// basin/formats/demo_set.hpp — the demonstration set: what the learner learns from.
//
// The paper's training data (Sec. IV.B–C, V): for each grasp type (rim, pinch, handle)
// three example grasps, each an equilibrium state — the wrist pose, the hand configuration
// h_c^e (D = 19 values) and the motor — reached in simulation, with the contacts per link
// there, and a bundle of reach-to-grasp trajectories (h_w^{0:e}, h_c^{0:e}, h_m^{0:e}) that
// all end in (nearly) that state: the attractor basin of Fig. 4. basin's set is made by a
// scripted teacher (sim/teacher.hpp) and shipped in data/demos/, so the learner never runs
// the simulator, and the format needs none: learn links basin::formats, not basin::sim. The training
// objects' point clouds, as a depth camera sees them, ship beside it.
//
// File: data/demos/demos.json (JSON, format_version 1). World frame = table frame, metres,
// seconds, radians; poses are 7 numbers [x, y, z, qw, qx, qy, qz] (unit quaternion, stored
// rounded to 1e-6 and renormalised on loading); positions are rounded to 10 µm,
// configurations and motor values to 1e-4, times to 0.1 ms.
//
//   {"format_version": 1,
//    "generator": "basin demonstrate --seed 1",
//    "seed": 1,
//    "hand": "pisa_iit_softhand_right",
//    "joint_names": ["thumb_abd_joint", ...],          // the order of every configuration
//    "link_names": ["wrist", "palm", ...],             // the hand's links, for "contacts"
//    "clouds": {"colander": {"files": ["colander_view0.pcd", ...], "voxel_m": 0.003}, ...},
//    "examples": [
//      {"type": "rim", "index": 0, "object": "colander",
//       "object_rest_pose": [...],          // world_T_object when the trial starts
//       "object_pose": [...],               // world_T_object at the equilibrium
//       "wrist_pose": [...],                // world_T_wrist at the equilibrium (h_w^e)
//       "object_T_wrist": [...],            // the grasp relative to the object: use this with
//                                           // the cloud (sensed at the rest pose)
//       "configuration": [19 values],       // h_c^e
//       "motor": 1.0,                       // h_m^e
//       "contacts": {"palm": 2, "index_distal": 1, ...},  // contacts per link at equilibrium
//       "tried": 12,                        // reach-to-grasp trajectories simulated
//       "bundle": [
//         {"t": [...],                      // N times, from 0 to the equilibrium
//          "world_T_wrist": [[7], ...],     // N wrist poses in the world
//          "final_T_wrist": [[7], ...],     // the same relative to the trajectory's final
//                                           // wrist pose: final⁻¹ · world_T_wrist(t)
//          "configuration": [[19], ...],    // N actual configurations (in contact they
//                                           // differ from the free-space closing)
//          "motor": [...],                  // N motor positions σ
//          "displacement_m": 0.004, "rotation_deg": 1.2}   // its trial's hold result
//       , ...]}, ...]}
//
// The clouds are PCD files (cloud::save_cloud, binary float64 x y z, no normals — the
// learner computes features itself), one per view of the object at its rest pose, each
// with its camera position as the viewpoint and thinned to one point per voxel
// (cloud::voxel_query_points). Views are kept apart rather than merged because surface
// normals are oriented towards a cloud's single viewpoint (cloud/features.hpp): compute
// features per view, then pool them.
//
// Errors: load_demo_set throws basin::FileError naming the file and the field, and for a
// format_version other than kDemoSetFormatVersion one naming that version.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "basin/core/pose.hpp"

namespace basin::formats {

inline constexpr int kDemoSetFormatVersion = 1;

struct DemoTrajectory {
  std::vector<double> t;
  std::vector<Pose> world_T_wrist;
  std::vector<Pose> final_T_wrist;
  std::vector<Eigen::VectorXd> configuration;
  std::vector<double> motor;
  double displacement_m = 0.0;
  double rotation_deg = 0.0;

  std::size_t size() const { return t.size(); }
};

struct DemoExample {
  std::string type;
  int index = 0;  ///< 0, 1, 2 within its type
  std::string object;
  Pose world_T_object_rest;
  Pose world_T_object;  ///< at the equilibrium
  Pose world_T_wrist;   ///< at the equilibrium
  Pose object_T_wrist;
  Eigen::VectorXd configuration;
  double motor = 1.0;
  std::vector<std::pair<std::string, int>> contacts;  ///< link name, contacts (> 0 only)
  int tried = 0;
  std::vector<DemoTrajectory> bundle;
};

struct DemoCloud {
  std::string object;
  std::vector<std::string> files;  ///< one per view, relative to the set's folder
  double voxel_m = 0.0;
};

struct DemoSet {
  int format_version = kDemoSetFormatVersion;
  std::string generator;
  std::uint64_t seed = 0;
  std::string hand;
  std::vector<std::string> joint_names;
  std::vector<std::string> link_names;
  std::vector<DemoCloud> clouds;
  std::vector<DemoExample> examples;

  /// Examples of one type, in index order.
  std::vector<const DemoExample*> of_type(const std::string& type) const;
  /// The cloud entry for an object, or null.
  const DemoCloud* cloud_of(const std::string& object) const;
};

/// Reads demos.json (see the header comment). Throws basin::FileError.
DemoSet load_demo_set(const std::string& path);
/// The set as JSON text (values rounded as documented).
std::string demo_set_to_json(const DemoSet& set);
/// Writes demos.json atomically. Throws FileError.
void save_demo_set(const std::string& path, const DemoSet& set);

}  // namespace basin::formats

// basin/learn/grasp_model.hpp — everything learned from a demonstration set (paper Sec. IV),
// and its file format.
//
// For each grasp type g (rim, pinch, handle):
//   * the configuration model C^g (Eq. 17, configuration_model.hpp);
//   * per example grasp b of that type:
//       - the contact models M^g_b = {M_i} (Eq. 14–16, contact_model.hpp), one per link
//         with enough features of the training object near it at the equilibrium;
//       - the equilibrium state: object_T_wrist (h_w^e relative to the object), the
//         configuration h_c^e, the motor h_m^e;
//       - the reach-to-grasp model (Sec. IV.C): the bundle of trajectories
//         (h_w^{0:e}, h_c^{0:e}, h_m^{0:e}), each resampled to a fixed number of waypoints at
//         equal fractions of its duration; wrist poses are final_T_wrist (relative to the
//         trajectory's own final wrist pose), so a trajectory re-bases onto any candidate
//         wrist pose by world_T_wrist(t) = world_T_candidate · final_T_wrist(t) (Sec. VI.C).
//
// Model file (models.json, JSON, format_version 1; another version is refused naming it):
//   {"format_version": 1, "generator": "basin learn", "hand": "...",
//    "joint_names": [...], "link_names": [...],
//    "options": {"contact": {...}, "configuration": {...}, "features": {...}, "waypoints": N},
//    "types": [{"name": "rim", "configuration_sigma": 0.1,
//               "examples": [{"index": 0, "object": "colander", "object_T_wrist": [7],
//                             "configuration": [D], "motor": 1.0,
//                             "contact_models": [{"link": "index_distal", "features": K,
//                                 "bandwidth": [σ_p, κ, σ_r], "kernels": [[p(3), q(wxyz 4), r(2), w_raw], ...]}],
//                             (w_raw: Eq. 14's weight before normalisation)
//                             "trajectories": [{"duration": s, "final_T_wrist": [[7] × N],
//                                 "configuration": [[D] × N], "motor": [N]}]}]}]}
// Poses are [x, y, z, qw, qx, qy, qz]. Doubles are written with round-trip precision, so a
// model file reloads bit for bit.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/core/pose.hpp"
#include "basin/density/kde.hpp"
#include "basin/learn/configuration_model.hpp"
#include "basin/learn/contact_model.hpp"

namespace basin::learn {

inline constexpr int kModelFormatVersion = 1;

/// One reach-to-grasp trajectory, resampled (Sec. IV.C).
struct ReachTrajectory {
  double duration = 0.0;              ///< seconds from start to equilibrium
  std::vector<Pose> final_T_wrist;    ///< N wrist poses relative to the final one
  std::vector<Eigen::VectorXd> configuration;  ///< N configurations h_c
  std::vector<double> motor;          ///< N motor positions h_m
  std::size_t size() const { return final_T_wrist.size(); }
};

/// Learned models of one example grasp.
struct ExampleModel {
  int index = 0;
  std::string object;
  Pose object_T_wrist;                 ///< equilibrium wrist pose relative to the object
  Eigen::VectorXd configuration;       ///< h_c^e
  double motor = 1.0;                  ///< h_m^e
  std::vector<ContactModel> contact_models;
  std::vector<ReachTrajectory> trajectories;
};

/// Learned models of one grasp type.
struct TypeModel {
  std::string name;
  double configuration_sigma = 0.1;
  std::vector<ExampleModel> examples;
  /// C^g (Eq. 17) over the examples' equilibrium configurations.
  density::VectorDensity configuration_model() const;
  /// N_Q^g: the largest number of contact models of an example of this type (Eq. 24 uses
  /// the number of query densities of the example being scored; see infer).
  int max_contact_models() const;
};

struct LearnOptions {
  ContactOptions contact;
  ConfigurationOptions configuration;
  double feature_radius = 0.015;  ///< neighbourhood of the surface features, m
  double feature_voxel = 0.0;     ///< features at one point per voxel (0: every point)
  int waypoints = 20;             ///< per resampled trajectory
  void validate() const;
};

struct GraspModels {
  int format_version = kModelFormatVersion;
  std::string generator = "basin learn";
  std::string hand;
  std::vector<std::string> joint_names;
  std::vector<std::string> link_names;
  LearnOptions options;
  std::vector<TypeModel> types;
  const TypeModel* type(const std::string& name) const;
};

/// Resamples a trajectory given at increasing times `t` to `n` waypoints at equal fractions
/// of its duration: positions, configurations and motor linearly, rotations by slerp.
/// Throws std::invalid_argument for mismatched sizes, fewer than one sample, n < 2 or
/// times that do not increase.
ReachTrajectory resample_trajectory(const std::vector<double>& t, const std::vector<Pose>& final_T_wrist,
                                    const std::vector<Eigen::VectorXd>& configuration,
                                    const std::vector<double>& motor, int n);

/// Model files (see the header comment). save is atomic; load throws basin::FileError
/// naming the file and the field, or the unsupported format_version.
void save_models(const std::string& path, const GraspModels& models);
GraspModels load_models(const std::string& path);

/// A table per grasp type: examples, contact models and their links, feature counts,
/// trajectories (what `basin learn` and `basin models --show` print).
std::string models_table(const GraspModels& models);
/// The same as JSON: {"types":[{"name":..., "examples":[{"index":..., "contact_models":N,
/// "links":[...], "features":[...], "trajectories":N}]}]}.
std::string models_summary_json(const GraspModels& models);

}  // namespace basin::learn

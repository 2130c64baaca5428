// basin/learn/contact_model.hpp — contact models M_i (paper Sec. IV.A, Eq. 13–16).
//
// Given the features x_j = (v_j, r_j), v_j = (p_j, q_j), of the training object (as the
// demonstration saw it) and the hand posed at the equilibrium state, the contact model of
// link L_i is a kernel set over (u, r), u the pose of the link relative to a surface
// feature's frame:
//
//   w_ij = exp(−λ ‖p_j − a_ij‖²)  if ‖p_j − a_ij‖ < δ,  else 0                     (Eq. 14)
//   u_ij = v_j⁻¹ ∘ s_i            (feature_T_link = world_T_feature⁻¹ · world_T_link) (Eq. 15)
//   M_i(u, r) ≃ (1/Z) Σ_j w_ij N3(p|p_ij, σ_p) Θ(q|q_ij, σ_q) N2(r|r_j, σ_r)      (Eq. 16)
//
// a_ij is the point of L_i's surface closest to p_j (hand/geometry.hpp; a feature inside the
// link is at distance |signed distance| from its surface). Z normalises the weights.
//
// Choices (DESIGN.md's table; all settable and written into model files):
//   * δ = 0.01 m; λ = 3/δ² by default (3·10⁴ /m²), so the weight is e⁻³ ≈ 0.05 at the
//     cut-off and falls off smoothly before it;
//   * σ_p = 5 mm (DESIGN.md), κ = 200 (`basin learn --sigma-position`, `--kappa`; the bandwidth
//     sweep is in docs/decisions.md); σ_r from the spread of the model's own curvatures
//     (cloud::descriptor_bandwidth_from_spread: Silverman's rule, at least 1 /m);
//   * a link with fewer than 30 features within δ gets no model (N_M ≤ N_L);
//   * principal directions have no sign (cloud/features.hpp), so a feature's frame is known
//     only up to a half turn H about its normal. With symmetrise_half_turn (default on) each
//     feature enters twice, as u_ij and as H⁻¹ ∘ u_ij (weights halved): the model is then
//     invariant to the sign convention, and so are the query densities built from it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "basin/density/kde.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/hand/kinematics.hpp"

namespace basin::learn {

struct ContactOptions {
  double cutoff_m = 0.01;          ///< δ, metres (> 0)
  double lambda = 0.0;             ///< λ, 1/m²; 0 → 3/δ²
  int min_features = 30;           ///< fewer features within δ → no model
  double sigma_position = 0.005;   ///< σ_p, metres (the query densities inherit it)
  double kappa = 200.0;            ///< σ_q
  double sigma_descriptor = 0.0;   ///< σ_r, 1/m; 0 → from the spread of the model's curvatures
  double min_sigma_descriptor = 1.0;  ///< lower bound of the spread rule, 1/m
  bool symmetrise_half_turn = true;
  density::Truncation truncation;  ///< evaluation cut-off of the model's density

  /// λ in use: `lambda`, or 3/δ² when it is 0.
  double effective_lambda() const { return lambda > 0 ? lambda : 3.0 / (cutoff_m * cutoff_m); }
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// The weight of Eq. 14 for a feature at distance d from the link surface.
double contact_weight(double distance, const ContactOptions& options);

/// One contact model M_i.
struct ContactModel {
  int link = -1;            ///< index into HandModel::links()
  std::string link_name;
  int feature_count = 0;    ///< K_Mi: features within δ (before symmetrisation)
  /// w_ij of Eq. 14 per kernel (halved for half-turn twins), before the 1/Z of Eq. 16; the
  /// density is built from exactly these, so a model file reloads bit for bit.
  std::vector<double> raw_weights;
  density::FeatureDensity density;  ///< over (u = feature_T_link, r)
};

/// M_i for one link, or nothing when fewer than options.min_features features lie within δ.
/// `data` holds the hand posed at the equilibrium state (forward_kinematics done);
/// features are in the same (world) frame. Throws std::invalid_argument for a bad link.
std::optional<ContactModel> learn_contact_model(const hand::HandModel& model, hand::HandData& data, int link,
                                                const std::vector<density::Feature>& features,
                                                const ContactOptions& options);

/// Contact models of every contact link of the hand (model.contact_links()) that has enough
/// features, in the order of those links.
std::vector<ContactModel> learn_contact_models(const hand::HandModel& model, hand::HandData& data,
                                               const std::vector<density::Feature>& features,
                                               const ContactOptions& options);

/// A half turn about a feature frame's normal (its z axis).
Pose half_turn_about_normal();

}  // namespace basin::learn

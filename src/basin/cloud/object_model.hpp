// basin/cloud/object_model.hpp — the object model O (paper Section III.C, Eq. 12).
//
//   O(v, r) ≡ pdf^O(v, r) ≃ Σ_{j=1..K_O} w_j K(v, r | x_j, σ_x),   w_j = 1/K_O      (Eq. 12)
//
// a kernel set over the features x_j = (v_j, r_j) of one partial view (features.hpp), with
// the kernel of Eq. 4: σ_p and κ from density::Bandwidth (defaults 5 mm and 200), and σ_r
// chosen from the spread of the model's own curvatures unless fixed:
//
//   σ_r = max(σ_min, A · K^(−1/6)),   A = ½ (A_1 + A_2),
//   A_i = min(std(r_i), IQR(r_i)/1.349)   (std(r_i) alone when IQR(r_i) = 0)
//
// This is the Scott/Silverman rule for a d = 2 Gaussian kernel density (h = A·K^(−1/(d+4)))
// with Silverman's robust scale A, made isotropic by averaging the two coordinates (the
// kernel N2 is isotropic). σ_min (default 1 /m) keeps the bandwidth above the curvature
// estimation noise on flat or uniform objects. Example: K = 1 000 features whose k1, k2
// spread with A = 20 /m give σ_r = 6.3 /m.
//
// Principal directions are unsigned (features.hpp): with symmetrise_half_turn every feature
// enters twice, with its frame and with the frame turned half a turn about the normal
// (weights 1/(2K)), so that O does not depend on basin's sign convention. Off by default.
#pragma once

#include <vector>

#include "basin/cloud/features.hpp"
#include "basin/cloud/mesh.hpp"
#include "basin/density/kde.hpp"

namespace basin::cloud {

struct ObjectModelOptions {
  FeatureOptions features;             ///< neighbourhood radius, voxel, min neighbours
  density::Bandwidth bandwidth;        ///< σ_p and κ; σ_r used only if !descriptor_from_spread
  bool descriptor_from_spread = true;  ///< σ_r by the rule above
  double min_descriptor_bandwidth = 1.0;  ///< σ_min, 1/m
  bool symmetrise_half_turn = false;   ///< add each feature's half-turned twin
  density::Truncation truncation;      ///< kernel cut-off for evaluation

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// The object model: its features (in the cloud's frame) and their kernel density.
struct ObjectModel {
  std::vector<density::Feature> features;
  density::FeatureDensity density;
};

/// σ_r by the rule above; throws std::invalid_argument for an empty feature set.
double descriptor_bandwidth_from_spread(const std::vector<density::Feature>& features,
                                        double min_bandwidth = 1.0);

/// O from a cloud: compute_features(cloud, options.features), then the density. Throws
/// std::invalid_argument if the cloud yields no feature (too few points or neighbours).
ObjectModel make_object_model(const PointCloud& cloud, const ObjectModelOptions& options = {});

/// O from given features.
ObjectModel make_object_model(std::vector<density::Feature> features, const ObjectModelOptions& options = {});

}  // namespace basin::cloud

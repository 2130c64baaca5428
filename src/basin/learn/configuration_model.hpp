// basin/learn/configuration_model.hpp — the equilibrium hand-configuration model C^g
// (paper Sec. IV.B, Eq. 17).
//
//   C^g(h_c) ≡ Σ_{j=1..k} N_D(h_c | h_c^e(j), σ_hc)                                  (Eq. 17)
//
// a mixture over the k examples' equilibrium configurations of grasp type g, normalised
// here (weights 1/k) so that −log C^g is comparable across types with different k.
// σ_hc defaults to 0.1 rad (≈ 6°) per coordinate: about the spread of a joint between the
// examples of one grasp type in the shipped demonstrations, and small against the 0–45°
// range of a half rolling joint. Configurations are in the hand's coordinate order.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "basin/density/kde.hpp"

namespace basin::learn {

struct ConfigurationOptions {
  double sigma = 0.1;  ///< σ_hc, radians (coordinate units)
  void validate() const;
};

/// C^g from the examples' equilibrium configurations (all of the same size, finite).
/// Throws std::invalid_argument for an empty set, mismatched sizes or a bad σ.
density::VectorDensity learn_configuration_model(const std::vector<Eigen::VectorXd>& equilibria,
                                                 const ConfigurationOptions& options = {});

}  // namespace basin::learn

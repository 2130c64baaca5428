#include "basin/learn/configuration_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace basin::learn {

void ConfigurationOptions::validate() const {
  if (!(sigma > 0) || !std::isfinite(sigma))
    throw std::invalid_argument("configuration model: sigma must be finite and > 0, got " + std::to_string(sigma));
}

density::VectorDensity learn_configuration_model(const std::vector<Eigen::VectorXd>& equilibria,
                                                 const ConfigurationOptions& options) {
  options.validate();
  if (equilibria.empty()) throw std::invalid_argument("configuration model: no equilibrium configurations");
  std::vector<double> weights(equilibria.size(), 1.0 / static_cast<double>(equilibria.size()));
  return density::VectorDensity(equilibria, std::move(weights), options.sigma);  // Eq. 17
}

}  // namespace basin::learn

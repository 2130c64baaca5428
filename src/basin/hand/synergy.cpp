#include "basin/hand/synergy.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace basin::hand {

namespace {
void check_size(const HandModel& model, const Eigen::VectorXd& q) {
  if (q.size() != model.num_dofs()) {
    throw std::invalid_argument("hand configuration has " + std::to_string(q.size()) +
                                " values, hand '" + model.name() + "' has " +
                                std::to_string(model.num_dofs()) + " joints");
  }
}
}  // namespace

Eigen::VectorXd free_space_closing(const HandModel& model, double sigma) {
  if (!std::isfinite(sigma) || sigma < 0.0 || sigma > 1.0) {
    std::ostringstream msg;
    msg << "motor position sigma = " << sigma << " is outside [0, 1]";
    throw std::invalid_argument(msg.str());
  }
  const Synergy& s = model.synergy();
  const double lambda = sigma * s.closing_multiplier;  // Eq. (4): λ(σ) = σ·λ₁
  const Eigen::VectorXd q = lambda * s.transmission.cwiseQuotient(s.stiffness);  // Eq. (2): λ K⁻¹Rᵀ
  return q.cwiseMax(model.lower_limits()).cwiseMin(model.upper_limits());        // Eq. (3)
}

double tendon_displacement(const HandModel& model, const Eigen::VectorXd& q) {
  check_size(model, q);
  return model.synergy().transmission.dot(q);  // Eq. (2): t = R·q
}

Eigen::VectorXd synergy_torques(const HandModel& model, const Eigen::VectorXd& q,
                                double motor_torque) {
  check_size(model, q);
  const Synergy& s = model.synergy();
  const double tension = s.actuator_reduction * motor_torque;     // λ = a_r·τ_σ
  return s.transmission * tension - s.stiffness.cwiseProduct(q);  // Eq. (1)
}

}  // namespace basin::hand

// basin/hand/synergy.hpp — the adaptive synergy: one motor, one tendon, D elastic joints.
//
// The model (Catalano et al.'s soft synergy, as in the SoftHand's simulation plugin):
//   * the motor, through the reduction a_r, pulls a tendon with tension λ = a_r·τ_σ
//     (τ_σ the motor torque); the tendon acts on coordinate i with transmission ratio R_i
//     against a joint spring K_i:
//         τ_i = R_i·a_r·τ_σ − K_i·q_i = R_i·λ − K_i·q_i;                         (1)
//   * in equilibrium without contact the hand takes the configuration of least elastic
//     energy ½ qᵀKq compatible with the tendon displacement t = R·q:
//         q = K⁻¹Rᵀ (R K⁻¹ Rᵀ)⁻¹ t,   i.e.   q_i = λ·R_i/K_i  with  λ = t / Σ_j R_j²/K_j; (2)
//     contact stops the blocked joints while the free ones keep closing (simulated in sim).
//
// Free-space closing with joint limits (what "mapped onto the joint limits" means here).
//   Adding the limits l ≤ q ≤ u to (2), the least-energy configuration for a tendon
//   displacement t is, by the KKT conditions of this separable quadratic program,
//         q_i(λ) = clamp(λ·R_i/K_i, l_i, u_i),                                     (3)
//   with λ ≥ 0 the one multiplier solving R·q(λ) = t. t(λ) is non-decreasing in λ, so λ
//   (the tendon tension) parametrises the closing as well as t does. The motor position
//   σ ∈ [0, 1] is mapped linearly onto it:
//         λ(σ) = σ·λ₁,   q(σ) = clamp(σ·λ₁·K⁻¹Rᵀ, l, u),                             (4)
//   where λ₁ is the smallest multiplier at which every "closed" coordinate c (the synergy
//   file's "closed_joints"; by default every coordinate with R_c ≠ 0) has reached the limit
//   it is driven towards:
//         λ₁ = max_c  L_c·K_c / R_c,   L_c = u_c if R_c > 0, l_c if R_c < 0.
//   Properties: q(0) = clamp(0, l, u) (the open hand); every q_i(σ) is monotone in σ
//   (non-decreasing if R_i > 0, non-increasing if R_i < 0, constant if R_i = 0); q(σ) is
//   always within the limits; at σ = 1 every closed coordinate is at its limit and every
//   other coordinate is at λ₁·R_i/K_i (clamped).
//   For the SoftHand (K = 1, R = 1 and limits [0, π/4] on every flexion half-angle):
//   λ₁ = π/4, so at σ = 1 every rolling joint is flexed by π/2 in total, the thumb's
//   abduction is 1.3·π/4 ≈ 1.02 rad, and the finger abductions are R·π/4 (−0.157, 0,
//   0.157, 0.314 rad for index, middle, ring, little): "as the transmission ratios say".
//   (σ is basin's normalised motor position; the original simulation plugin scales its
//   motor command differently, so its σ and this one are not interchangeable.)
#pragma once

#include <Eigen/Core>

#include "basin/hand/hand_model.hpp"

namespace basin::hand {

/// Eq. (4): the free-space configuration at motor position σ ∈ [0, 1].
/// Throws std::invalid_argument if σ is not finite or outside [0, 1].
Eigen::VectorXd free_space_closing(const HandModel& model, double sigma);

/// Tendon displacement t = R·q (Eq. 2). Throws std::invalid_argument on a wrong size.
double tendon_displacement(const HandModel& model, const Eigen::VectorXd& q);

/// Eq. (1): joint torques τ = R·λ − K·q for tendon tension λ = a_r·τ_σ, given the motor
/// torque τ_σ. Throws std::invalid_argument on a wrong size.
Eigen::VectorXd synergy_torques(const HandModel& model, const Eigen::VectorXd& q,
                                double motor_torque);

}  // namespace basin::hand

// tests/infer/tiny_hand.hpp — a one-link "hand" whose kinematics a test can write out by
// hand, and brute-force oracles of the likelihood's densities (header only).
//
// The hand: a wrist (no geometry) and a fingertip box 20 × 16 × 30 mm (half extents 10, 8,
// 15 mm) centred on its own frame, on a hinge about x whose origin is 5 cm along the wrist's
// z axis:  wrist_T_tip(q) = (0, 0, 0.05) · Rot(x, q),  q ∈ [−1, 1].
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "basin/core/pose.hpp"
#include "basin/hand/hand_model.hpp"
#include "../support/tiny_hand.hpp"

namespace basin::infer::testing {

using basin::testing::kTinySynergy;
using basin::testing::kTinyUrdf;
using basin::testing::tiny_hand;

/// wrist_T_tip(q), composed by hand.
inline Pose tiny_wrist_T_tip(double q) {
  return Pose(Eigen::Vector3d(0, 0, 0.05), Eigen::Quaterniond(Eigen::AngleAxisd(q, Eigen::Vector3d::UnitX())));
}

/// log N3(p | μ, σ) written out.
inline double brute_log_n3(const Eigen::Vector3d& p, const Eigen::Vector3d& mu, double sigma) {
  return -1.5 * std::log(2 * M_PI * sigma * sigma) - (p - mu).squaredNorm() / (2 * sigma * sigma);
}

/// log Θ(q | μ, κ) of Eq. 5 written out, C4(κ) = κ / (4π² I1(κ)) with the standard
/// library's Bessel function.
inline double brute_log_theta(const Eigen::Quaterniond& q, const Eigen::Quaterniond& mu, double kappa) {
  const double d = q.coeffs().dot(mu.coeffs());
  const double log_c4 = std::log(kappa) - std::log(4 * M_PI * M_PI) - std::log(std::cyl_bessel_i(1.0, kappa));
  const double a = kappa * d, b = -kappa * d, m = std::max(a, b);
  return log_c4 + m + std::log(std::exp(a - m) + std::exp(b - m)) - std::log(2.0);
}

/// log Σ_j w_j N3 Θ over explicit kernels (weights normalised here), exact.
inline double brute_log_pose_density(const std::vector<Pose>& kernels, const std::vector<double>& weights, double sigma,
                                     double kappa, const Pose& s) {
  double total = 0;
  for (double w : weights) total += w;
  std::vector<double> t;
  for (std::size_t j = 0; j < kernels.size(); ++j)
    t.push_back(std::log(weights[j] / total) + brute_log_n3(s.position, kernels[j].position, sigma) +
                brute_log_theta(s.rotation, kernels[j].rotation, kappa));
  double m = -INFINITY;
  for (double x : t) m = std::max(m, x);
  double sum = 0;
  for (double x : t) sum += std::exp(x - m);
  return m + std::log(sum);
}

}  // namespace basin::infer::testing

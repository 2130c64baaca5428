// tests/density/theta_moments.hpp — sample moments of a Θ(·|μ, κ) sampler, shared by the
// tests of sample_theta and of the query densities' ThetaSampler.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Geometry>

namespace basin::density::testing {

struct ThetaMoments {
  double mean_abs = 0;           ///< E|μᵀq|
  double mean_gap = 0;           ///< E(1 − |μᵀq|)
  double positive = 0;           ///< the fraction with μᵀq > 0 (both antipodes drawn)
  Eigen::Vector3d second = Eigen::Vector3d::Zero();  ///< per-axis Σ ω² of μ⁻¹q (ω its rotation vector)
  double worst_norm_error = 0;   ///< max | |q| − 1 |
};

/// n draws q = sample() about mu.
template <typename Sample>
ThetaMoments theta_moments(const Eigen::Quaterniond& mu, std::size_t n, Sample sample) {
  ThetaMoments m;
  double sum_abs = 0, sum_gap = 0;
  std::size_t positive = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Quaterniond q = sample();
    m.worst_norm_error = std::max(m.worst_norm_error, std::abs(q.norm() - 1.0));
    const double d = mu.coeffs().dot(q.coeffs());
    sum_abs += std::abs(d);
    sum_gap += 1 - std::abs(d);
    positive += d > 0;
    Eigen::Quaterniond delta = mu.conjugate() * q;
    if (delta.w() < 0) delta.coeffs() = -delta.coeffs();
    const Eigen::AngleAxisd aa(delta);
    const Eigen::Vector3d omega = aa.angle() * aa.axis();
    m.second += omega.cwiseProduct(omega);
  }
  m.mean_abs = sum_abs / static_cast<double>(n);
  m.mean_gap = sum_gap / static_cast<double>(n);
  m.positive = static_cast<double>(positive) / static_cast<double>(n);
  return m;
}

}  // namespace basin::density::testing

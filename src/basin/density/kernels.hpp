// basin/density/kernels.hpp — the kernel of Eq. 4–5, in the log domain.
//
//   K(x | μ, σ) = N3(p | μ_p, σ_p) · Θ(q | μ_q, σ_q) · N2(r | μ_r, σ_r)          (Eq. 4)
//   Θ(q | μ_q, κ) = C4(κ) · (exp(κ μ_qᵀq) + exp(−κ μ_qᵀq)) / 2                    (Eq. 5)
//   C4(κ) = κ / (4π² I1(κ))   (the vMF constant on S^3 ⊂ R^4; Θ integrates to 1 over S^3)
//
// N_n is an isotropic Gaussian with standard deviation σ in every coordinate. Θ is a
// density on the unit quaternions (the sphere S^3, surface measure 2π²), antipodally
// symmetric so that it is a density on rotations: Θ(q) = Θ(−q).
//
// Units: positions in metres, σ_p in metres; κ (σ_q) dimensionless; descriptors in the
// units of the descriptor (principal curvatures: 1/m).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "basin/core/rng.hpp"

namespace basin::density {

/// log I1(κ), the modified Bessel function of the first kind, order 1, for κ > 0; stable
/// from 1e-300 to 1e300 (series for small κ, asymptotic expansion for large κ).
double log_bessel_i1(double kappa);
/// log I_ν(κ) for integer ν ≥ 0 (used by tests and by mean_resultant_length).
double log_bessel_i(int nu, double kappa);

/// log C4(κ) = log κ − log(4π²) − log I1(κ); κ > 0. Finite from κ = 1e-300 to 1e300.
double log_c4(double kappa);

/// log Θ(q | μ, κ) of Eq. 5; q and μ unit quaternions.
double log_theta(const Eigen::Quaterniond& q, const Eigen::Quaterniond& mu, double kappa);

/// Expected |μᵀq| under the vMF on S^3: A4(κ) = I2(κ)/I1(κ), the mean resultant length.
double mean_resultant_length(double kappa);

/// A sample of Θ(· | μ, κ): a vMF sample on S^3 by Wood's (1994) algorithm, then a
/// random sign (the antipodal pair).
Eigen::Quaterniond sample_theta(const Eigen::Quaterniond& mu, double kappa, Rng& rng);

/// log N_n(x | μ, σ I) given the squared distance |x − μ|², dimension n, and σ.
double log_gaussian(double squared_distance, int dimension, double sigma);

}  // namespace basin::density

// basin/density/kernels.hpp — the kernel of Eq. 4–5, in the log domain.
//
//   K(x | μ, σ) = N3(p | μ_p, σ_p) · Θ(q | μ_q, σ_q) · N2(r | μ_r, σ_r)          (Eq. 4)
//   Θ(q | μ_q, κ) = C4(κ) · (exp(κ μ_qᵀq) + exp(−κ μ_qᵀq)) / 2                    (Eq. 5)
//   C4(κ) = κ / (4π² I1(κ))   (the vMF constant on S^3 ⊂ R^4; Θ integrates to 1 over S^3)
//
// N_n is an isotropic Gaussian with standard deviation σ in every coordinate:
//   log N_n(x | μ, σ) = −(n/2) log(2π σ²) − |x − μ|² / (2σ²).
//
// Orientation conventions
//   * Quaternions are Eigen's: stored (x, y, z, w), constructed Quaternion(w, x, y, z). The
//     "quaternion dot product" μᵀq of Eq. 5 is the Euclidean product of the four
//     components, μ.w q.w + μ.x q.x + μ.y q.y + μ.z q.z, so the order does not matter there.
//   * Sign: q and −q are the same rotation. Θ is antipodally symmetric, Θ(q) = Θ(−q), so it
//     does not care which of the two a caller passes; kernel centres keep the sign they
//     were given; samplers return either sign with probability ½.
//   * Measure: Θ is a density with respect to the surface measure of the unit sphere S^3
//     (total 2π²), i.e. ∫_{S^3} Θ dS = 1. Seen as a density on SO(3) = S^3/±1 with the
//     rotation group's volume π², its value would be 2Θ; basin uses the S^3 convention
//     throughout (every kernel set carries the same constant, so likelihood ratios and
//     optimisers are unaffected).
//   * The dot product is taken as given, without renormalising q: pass unit quaternions.
//
// Numerics: log Θ = log C4 + κ|d| + log1p(e^{−2κ|d|}) − log 2 with d = μᵀq, which neither
// overflows (κ = 1e6) nor loses the small-κ limit. log I1 uses its power series below a
// switch point and its large-argument asymptotic expansion above it, both in the log
// domain; the two agree to ~1e-15 relative at the switch (tested).
//
// Units: positions in metres, σ_p in metres; κ (σ_q) dimensionless; descriptors in the
// units of the descriptor (principal curvatures: 1/m).
//
// Bad arguments (κ ≤ 0 or not finite, σ ≤ 0, negative squared distance, ν < 0) throw
// std::invalid_argument naming the value.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "basin/core/rng.hpp"

namespace basin::density {

/// log I1(κ), the modified Bessel function of the first kind, order 1, for κ ≥ 0 (−∞ at
/// 0); stable from 1e-300 to 1e300 (series for small κ, asymptotic expansion for large κ).
double log_bessel_i1(double kappa);
/// log I_ν(κ) for integer ν ≥ 0 and κ ≥ 0 (used by tests and by mean_resultant_length).
double log_bessel_i(int nu, double kappa);

/// log C4(κ) = log κ − log(4π²) − log I1(κ); κ > 0. Finite from κ = 1e-300 to 1e300.
/// Limits: κ → 0 gives log(1/(2π²)), the uniform density on S^3; κ → ∞ gives
/// log C4 ≈ log κ − log 4π² − κ + ½ log(2πκ) − log(1 − 3/(8κ) − …).
double log_c4(double kappa);

/// log Θ(q | μ, κ) of Eq. 5; q and μ unit quaternions, κ > 0.
double log_theta(const Eigen::Quaterniond& q, const Eigen::Quaterniond& mu, double kappa);

/// log((e^{κd} + e^{−κd}) / 2) = κ|d| + log1p(e^{−2κ|d|}) − log 2: the unnormalised part of
/// log Θ for d = μᵀq (log Θ = log_c4(κ) + log_cosh(κ d)).
double log_cosh(double x);

/// Expected |μᵀq| under Θ for large κ, exactly E[μᵀq] under the single vMF on S^3:
/// A4(κ) = I2(κ)/I1(κ), the mean resultant length. κ > 0.
double mean_resultant_length(double kappa);

/// A sample of Θ(· | μ, κ): a vMF sample on S^3 by Wood's (1994) algorithm, then a
/// random sign (the antipodal pair). μ unit, κ > 0. The sample is μ ⊗ δ with
/// δ = (w, √(1−w²) v): w the vMF "height" μᵀq drawn by Wood's rejection step, v uniform
/// on S^2 — left multiplication by μ is an isometry of R^4 taking the identity to μ.
/// Uses a variable number of draws from `rng` (the rejection step), deterministic per seed.
Eigen::Quaterniond sample_theta(const Eigen::Quaterniond& mu, double kappa, Rng& rng);

/// log N_n(x | μ, σ I) given the squared distance |x − μ|², dimension n ≥ 1, and σ > 0.
double log_gaussian(double squared_distance, int dimension, double sigma);

/// log of the Gaussian normaliser, −(n/2) log(2π σ²).
double log_gaussian_normaliser(int dimension, double sigma);

namespace detail {
/// The two branches of log_bessel_i, exposed for tests of the switch-over. The series is
/// valid for every κ ≥ 0 where I_ν(κ) is representable in the log domain (it is slow for
/// large κ); the asymptotic expansion needs κ ≫ ν².
double log_bessel_i_series(int nu, double kappa);
double log_bessel_i_asymptotic(int nu, double kappa);
/// κ at and above which log_bessel_i uses the asymptotic expansion: 25 + ν².
double log_bessel_i_switch(int nu);
/// log I_ν(κ) − κ, computed without cancellation for large κ.
double log_bessel_i_scaled(int nu, double kappa);
}  // namespace detail

}  // namespace basin::density

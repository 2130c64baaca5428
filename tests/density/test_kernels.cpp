// Oracles for kernels.hpp: long-double power series and std::cyl_bessel_i for log I_ν,
// numeric quadrature over S^3 for Θ's normalisation, moments of Θ by 1-D quadrature for the
// sampler, and the closed-form large-κ expansion of log C4.
#include <gtest/gtest.h>

#include "theta_moments.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "basin/density/kernels.hpp"
#include "quadrature.hpp"

namespace basin::density {
namespace {

using testing::composite_gauss;
using testing::gauss_legendre;
using testing::kPi;

/// log I_ν(x) from the power series summed in long double (independent of the library's
/// branches and precision).
double series_oracle(int nu, double x) {
  const long double y = 0.25L * static_cast<long double>(x) * x;
  long double term = 1.0L, sum = 1.0L;
  for (int k = 1; k < 20000; ++k) {
    term *= y / (static_cast<long double>(k) * (k + nu));
    sum += term;
    if (term < 1e-22L * sum) break;
  }
  long double log_prefactor = nu * std::log(0.5L * x);
  for (int k = 2; k <= nu; ++k) log_prefactor -= std::log(static_cast<long double>(k));
  return static_cast<double>(log_prefactor + std::log(sum));
}

std::vector<double> log_spaced(double lo, double hi, int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * i / (n - 1));
  return x;
}

TEST(LogBessel, MatchesLongDoubleSeriesAndStdAcrossRange) {
  for (int nu : {0, 1, 2}) {
    for (double x : log_spaced(1e-3, 700.0, 240)) {
      const double got = log_bessel_i(nu, x);
      const double tol = 2e-14 * std::max(1.0, std::abs(got));
      EXPECT_NEAR(got, series_oracle(nu, x), tol) << "nu=" << nu << " x=" << x;
      EXPECT_NEAR(got, std::log(std::cyl_bessel_i(static_cast<double>(nu), x)), 10 * tol) << "nu=" << nu << " x=" << x;
    }
  }
  for (double x : log_spaced(1e-3, 700.0, 50)) EXPECT_EQ(log_bessel_i1(x), log_bessel_i(1, x));
}

TEST(LogBessel, BranchesAgreeAtTheSwitch) {
  for (int nu : {0, 1, 2, 3}) {
    const double s = detail::log_bessel_i_switch(nu);
    for (double x : {s * (1 - 1e-9), s, s * (1 + 1e-9), 1.5 * s}) {
      const double series = detail::log_bessel_i_series(nu, x);
      const double asym = detail::log_bessel_i_asymptotic(nu, x);
      EXPECT_NEAR(series, asym, 1e-14 * std::abs(series)) << "nu=" << nu << " x=" << x;
    }
    // No step across the switch: the change over 2e-9·s is the derivative's,
    // d/dx log I_ν = I_{ν+1}/I_ν + ν/x (a jump of 1e-13 between the branches would show).
    const double dx = 1e-9 * s;
    const double step = log_bessel_i(nu, s + dx) - log_bessel_i(nu, s - dx);
    const double slope = std::cyl_bessel_i(nu + 1.0, s) / std::cyl_bessel_i(static_cast<double>(nu), s) + nu / s;
    EXPECT_NEAR(step, 2 * dx * slope, 1e-13) << "nu=" << nu;
  }
}

TEST(LogBessel, ExtremeArgumentsStayFiniteAndMatchLimits) {
  // Small: I1(x) = x/2 (1 + x²/8 + …).
  EXPECT_NEAR(log_bessel_i1(1e-300), std::log(0.5e-300), 1e-12);
  EXPECT_NEAR(log_bessel_i1(1e-8), std::log(0.5e-8), 1e-15);
  EXPECT_EQ(log_bessel_i1(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(log_bessel_i(0, 0.0), 0.0);
  // Large: I1(x) ≈ e^x / √(2πx) (1 − 3/(8x) − 15/(128 x²)).
  for (double x : {1e4, 1e6, 1e10, 1e300}) {
    const double expect = x - 0.5 * std::log(2 * kPi * x) + std::log1p(-3.0 / (8 * x) - 15.0 / (128 * x * x));
    EXPECT_NEAR(log_bessel_i1(x), expect, 4e-16 * x) << x;
    EXPECT_TRUE(std::isfinite(log_bessel_i1(x)));
  }
}

TEST(LogC4, FiniteAndMatchesLimits) {
  const double log4pi2 = std::log(4 * kPi * kPi);
  for (double k : log_spaced(1e-300, 1e300, 200)) EXPECT_TRUE(std::isfinite(log_c4(k))) << k;
  // κ → 0: the uniform density on S^3, 1/(2π²), times 1/(1 + κ²/8).
  EXPECT_NEAR(log_c4(1e-3), std::log(1 / (2 * kPi * kPi)) - std::log1p(1e-6 / 8), 1e-14);
  EXPECT_NEAR(log_c4(1e-300), std::log(1 / (2 * kPi * kPi)), 1e-14);
  // κ = 1e6: log κ − log 4π² − κ + ½ log(2πκ) − log(1 − 3/(8κ) − 15/(128κ²)).
  const double k = 1e6;
  const double asym = std::log(k) - log4pi2 - k + 0.5 * std::log(2 * kPi * k) - std::log1p(-3 / (8 * k) - 15 / (128 * k * k));
  EXPECT_NEAR(log_c4(k), asym, 1e-9);
  // Moderate κ against std::cyl_bessel_i.
  for (double kk : {0.5, 5.0, 50.0, 200.0, 600.0})
    EXPECT_NEAR(log_c4(kk), std::log(kk / (4 * kPi * kPi * std::cyl_bessel_i(1.0, kk))), 1e-12 * std::max(1.0, kk));
}

/// q = μ ⊗ h(ψ, θ, φ), h in hyperspherical coordinates about the identity; dS = sin²ψ sinθ.
Eigen::Quaterniond hyperspherical(double psi, double theta, double phi) {
  return Eigen::Quaterniond(std::cos(psi), std::sin(psi) * std::cos(theta), std::sin(psi) * std::sin(theta) * std::cos(phi),
                            std::sin(psi) * std::sin(theta) * std::sin(phi));
}

double integrate_theta_over_s3(const Eigen::Quaterniond& pole, const Eigen::Quaterniond& mu, double kappa,
                               const std::vector<std::pair<double, double>>& psi_nodes, int n_theta, int n_phi) {
  const auto theta_nodes = gauss_legendre(n_theta, 0.0, kPi);
  double total = 0.0;
  for (const auto& [psi, wpsi] : psi_nodes) {
    const double s2 = std::sin(psi) * std::sin(psi);
    for (const auto& [theta, wtheta] : theta_nodes) {
      double ring = 0.0;
      for (int k = 0; k < n_phi; ++k) {  // trapezoid: spectrally accurate for periodic φ
        const double phi = 2 * kPi * k / n_phi;
        ring += std::exp(log_theta(pole * hyperspherical(psi, theta, phi), mu, kappa));
      }
      total += wpsi * wtheta * s2 * std::sin(theta) * ring * (2 * kPi / n_phi);
    }
  }
  return total;
}

TEST(Theta, IntegratesToOneOverS3) {
  const Eigen::Quaterniond mu = Eigen::Quaterniond(0.3, -0.5, 0.7, 0.2).normalized();
  // Coordinates centred on μ: nodes packed near both modes (ψ = 0 and ψ = π).
  for (double kappa : {0.5, 5.0, 50.0, 200.0, 2000.0, 1e5}) {
    const double a = std::min(kPi / 3, 12.0 / std::sqrt(kappa));
    const auto psi = composite_gauss({0.0, a, kPi - a, kPi}, 8, 24);
    const double integral = integrate_theta_over_s3(mu, mu, kappa, psi, 6, 8);
    EXPECT_NEAR(integral, 1.0, 1e-3) << "kappa=" << kappa;
  }
  // Coordinates not aligned with μ: the integrand varies in all three angles.
  for (double kappa : {0.5, 5.0, 50.0}) {
    const auto psi = composite_gauss({0.0, kPi}, 4, 24);
    const double integral = integrate_theta_over_s3(Eigen::Quaterniond::Identity(), mu, kappa, psi, 96, 96);
    EXPECT_NEAR(integral, 1.0, 1e-3) << "kappa=" << kappa;
  }
}

TEST(Theta, AntipodalAndMatchesDirectFormula) {
  const Eigen::Quaterniond mu = Eigen::Quaterniond(0.1, 0.9, -0.3, 0.2).normalized();
  Rng rng(5);
  for (int i = 0; i < 50; ++i) {
    Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    q.normalize();
    const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
    for (double kappa : {0.5, 200.0, 1e6}) {
      EXPECT_EQ(log_theta(q, mu, kappa), log_theta(minus_q, mu, kappa));
      EXPECT_EQ(log_theta(q, mu, kappa), log_theta(q, Eigen::Quaterniond(-mu.w(), -mu.x(), -mu.y(), -mu.z()), kappa));
    }
    for (double kappa : {0.5, 5.0, 200.0}) {  // Eq. 5 evaluated directly where it is representable
      const double d = mu.w() * q.w() + mu.x() * q.x() + mu.y() * q.y() + mu.z() * q.z();
      const double c4 = kappa / (4 * kPi * kPi * std::cyl_bessel_i(1.0, kappa));
      EXPECT_NEAR(log_theta(q, mu, kappa), std::log(c4 * (std::exp(kappa * d) + std::exp(-kappa * d)) / 2), 1e-11);
    }
  }
  // No overflow at the mode for huge κ: log Θ(μ) = log C4 + κ (+ log1p(e^{−2κ}) − log 2).
  EXPECT_NEAR(log_theta(mu, mu, 1e6), log_c4(1e6) + 1e6 - std::log(2.0), 1e-9);
}

TEST(Theta, MeanResultantLengthMatchesBesselRatio) {
  for (double kappa : {0.1, 1.0, 10.0, 100.0, 600.0})
    EXPECT_NEAR(mean_resultant_length(kappa), std::cyl_bessel_i(2.0, kappa) / std::cyl_bessel_i(1.0, kappa), 1e-13);
  EXPECT_NEAR(1 - mean_resultant_length(1e6), 1.5e-6 - 0.375e-12, 2e-15);  // 1 − A4 ≈ 3/(2κ) − 3/(8κ²)
  EXPECT_NEAR(mean_resultant_length(1e-6), 1e-6 / 4, 1e-18);               // A4 ≈ κ/4
}

/// E|μᵀq| and E(1 − |μᵀq|) under Θ by 1-D quadrature: the height w = μᵀq has density
/// ∝ cosh(κw) √(1 − w²) on [−1, 1]. With w = 1 − t² (smooth at the mode, nodes packed
/// geometrically towards it for large κ): dw ∝ 2t dt, √(1 − w²) = t √(2 − t²).
std::pair<double, double> expected_abs_dot_and_gap(double kappa) {
  std::vector<double> breaks = {0.0};
  for (int k = 8; k >= 0; --k) breaks.push_back(std::pow(10.0, -0.5 * k));
  double num = 0, gap = 0, den = 0;
  for (const auto& [t, h] : composite_gauss(breaks, 2, 24)) {
    const double u = t * t;  // 1 − w
    const double f = std::exp(-kappa * u) * (1 + std::exp(-2 * kappa * (1 - u))) * t * std::sqrt(2 - u) * 2 * t;
    num += h * (1 - u) * f;
    gap += h * u * f;
    den += h * f;
  }
  return {num / den, gap / den};
}

TEST(SampleTheta, MeanResultantLength) {
  const Eigen::Quaterniond mu = Eigen::Quaterniond(0.4, 0.1, -0.8, 0.3).normalized();
  const int n = 200000;
  for (double kappa : {0.5, 5.0, 20.0, 200.0, 2000.0, 1e5}) {
    Rng rng(42);
    const testing::ThetaMoments m = testing::theta_moments(mu, n, [&] { return sample_theta(mu, kappa, rng); });
    ASSERT_LE(m.worst_norm_error, 1e-12);
    const double mean_abs = m.mean_abs;
    const auto [expect_abs, expect_gap] = expected_abs_dot_and_gap(kappa);
    EXPECT_NEAR(mean_abs, expect_abs, 0.01 * expect_abs) << "kappa=" << kappa;
    EXPECT_NEAR(m.mean_gap, expect_gap, 0.01 * expect_gap) << "kappa=" << kappa;
    if (kappa >= 20) {
      // Here E|d| = I2/I1 to 1e-8; test the gap to 1, which 1 % of A4 itself would not.
      const double a4 = mean_resultant_length(kappa);
      EXPECT_NEAR(mean_abs, a4, 0.01 * a4);
      EXPECT_NEAR(m.mean_gap, 1 - a4, 0.01 * (1 - a4)) << "kappa=" << kappa;
    }
    EXPECT_NEAR(m.positive, 0.5, 0.005) << "both antipodes";
    // Isotropic tangent spread: equal per-axis second moments of the rotation vector.
    const double avg = m.second.mean();
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.second[a], avg, 0.02 * avg) << "kappa=" << kappa << " axis " << a;
  }
}

TEST(SampleTheta, SameSeedSameSamples) {
  const Eigen::Quaterniond mu = Eigen::Quaterniond(0.4, 0.1, -0.8, 0.3).normalized();
  Rng a(7), b(7), c(8);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Quaterniond qa = sample_theta(mu, 200, a), qb = sample_theta(mu, 200, b), qc = sample_theta(mu, 200, c);
    ASSERT_EQ(qa.coeffs(), qb.coeffs());
    differs |= qa.coeffs() != qc.coeffs();
  }
  EXPECT_TRUE(differs);
}

TEST(Kernels, GaussianMatchesDirectFormula) {
  EXPECT_NEAR(log_gaussian(0.0, 3, 0.005), std::log(std::pow(2 * kPi * 0.005 * 0.005, -1.5)), 1e-12);
  EXPECT_NEAR(log_gaussian(2.0, 2, 1.5), std::log(std::exp(-2.0 / (2 * 1.5 * 1.5)) / (2 * kPi * 1.5 * 1.5)), 1e-14);
}

TEST(Kernels, BadArgumentsThrow) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Rng rng(1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double k : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW(log_c4(k), std::invalid_argument) << k;
    EXPECT_THROW(log_theta(q, q, k), std::invalid_argument) << k;
    EXPECT_THROW(sample_theta(q, k, rng), std::invalid_argument) << k;
    EXPECT_THROW(mean_resultant_length(k), std::invalid_argument) << k;
  }
  EXPECT_THROW(log_bessel_i1(-1.0), std::invalid_argument);
  EXPECT_THROW(log_bessel_i1(nan), std::invalid_argument);
  EXPECT_THROW(log_bessel_i(-1, 1.0), std::invalid_argument);
  EXPECT_THROW(log_gaussian(1.0, 3, 0.0), std::invalid_argument);
  EXPECT_THROW(log_gaussian(1.0, 3, -1.0), std::invalid_argument);
  EXPECT_THROW(log_gaussian(1.0, 0, 1.0), std::invalid_argument);
  EXPECT_THROW(log_gaussian(-1.0, 3, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace basin::density

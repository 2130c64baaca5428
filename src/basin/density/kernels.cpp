#include "basin/density/kernels.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace basin::density {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLog2 = 0.69314718055994530942;
const double kLog4PiSq = std::log(4.0 * kPi * kPi);
const double kLog2Pi = std::log(2.0 * kPi);
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string number(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

void check_kappa(double kappa, const char* where) {
  if (!(kappa > 0.0) || !std::isfinite(kappa))
    throw std::invalid_argument(std::string(where) + ": kappa must be positive and finite, got " + number(kappa));
}

void check_bessel_args(int nu, double x, const char* where) {
  if (nu < 0) throw std::invalid_argument(std::string(where) + ": order nu must be >= 0, got " + std::to_string(nu));
  if (!(x >= 0.0))
    throw std::invalid_argument(std::string(where) + ": argument must be >= 0, got " + number(x));
}

}  // namespace

namespace detail {

double log_bessel_i_switch(int nu) { return 25.0 + static_cast<double>(nu) * nu; }

}  // namespace detail
namespace {

// log Σ_k ν! (x²/4)^k / (k! (k+ν)!), the series of I_ν without its prefactor (x/2)^ν / ν!:
// all terms positive, so the sum is accurate to a few ulps.
double log_series_sum(int nu, double x) {
  const double y = 0.25 * x * x;
  double term = 1.0, sum = 1.0;
  for (int k = 1; k < 100000; ++k) {
    term *= y / (static_cast<double>(k) * static_cast<double>(k + nu));
    sum += term;
    if (term < 1e-17 * sum) break;
  }
  return std::log(sum);
}

}  // namespace
namespace detail {

// I_ν(x) = (x/2)^ν / ν! · Σ_k ν! (x²/4)^k / (k! (k+ν)!), the prefactor in the log domain.
double log_bessel_i_series(int nu, double x) {
  check_bessel_args(nu, x, "log_bessel_i_series");
  if (x == 0.0) return nu == 0 ? 0.0 : -kInf;
  if (std::isinf(x)) return kInf;
  return nu * std::log(0.5 * x) - std::lgamma(nu + 1.0) + log_series_sum(nu, x);
}

// I_ν(x) ~ e^x / √(2πx) · Σ_k (−1)^k a_k(ν) / x^k,
//   a_k(ν) = (4ν² − 1²)(4ν² − 3²)…(4ν² − (2k−1)²) / (k! 8^k),
// summed until the terms stop shrinking or fall below 1e-17 (the error of the optimally
// truncated expansion is ~e^{−2x}, below rounding for x ≥ 25).
double log_bessel_i_asymptotic(int nu, double x) {
  check_bessel_args(nu, x, "log_bessel_i_asymptotic");
  if (std::isinf(x)) return kInf;
  const double mu = 4.0 * nu * nu;
  double term = 1.0, tail = 0.0;  // tail = Σ_{k≥1}
  for (int k = 1; k < 1000; ++k) {
    const double odd = 2.0 * k - 1.0;
    const double next = -term * (mu - odd * odd) / (8.0 * k * x);
    if (std::abs(next) >= std::abs(term) && k > 1) break;  // the expansion starts to diverge
    term = next;
    tail += term;
    if (std::abs(term) < 1e-17 * (1.0 + tail) || term == 0.0) break;
  }
  return x - 0.5 * (kLog2Pi + std::log(x)) + std::log1p(tail);
}

double log_bessel_i_scaled(int nu, double x) {
  check_bessel_args(nu, x, "log_bessel_i_scaled");
  if (x < log_bessel_i_switch(nu)) return log_bessel_i_series(nu, x) - x;
  // The asymptotic branch without adding and subtracting x.
  if (std::isinf(x)) return -kInf;
  const double mu = 4.0 * nu * nu;
  double term = 1.0, tail = 0.0;
  for (int k = 1; k < 1000; ++k) {
    const double odd = 2.0 * k - 1.0;
    const double next = -term * (mu - odd * odd) / (8.0 * k * x);
    if (std::abs(next) >= std::abs(term) && k > 1) break;
    term = next;
    tail += term;
    if (std::abs(term) < 1e-17 * (1.0 + tail) || term == 0.0) break;
  }
  return -0.5 * (kLog2Pi + std::log(x)) + std::log1p(tail);
}

}  // namespace detail

double log_bessel_i(int nu, double kappa) {
  check_bessel_args(nu, kappa, "log_bessel_i");
  return kappa < detail::log_bessel_i_switch(nu) ? detail::log_bessel_i_series(nu, kappa)
                                                 : detail::log_bessel_i_asymptotic(nu, kappa);
}

double log_bessel_i1(double kappa) { return log_bessel_i(1, kappa); }

double log_c4(double kappa) {
  check_kappa(kappa, "log_c4");
  // Series branch: I1(κ) = (κ/2) Σ, so log κ − log I1 = log 2 − log Σ exactly, without the
  // cancellation of log κ − log(κ/2) (~1e-13 at κ = 1e-300).
  if (kappa < detail::log_bessel_i_switch(1)) return kLog2 - kLog4PiSq - log_series_sum(1, kappa);
  return std::log(kappa) - kLog4PiSq - log_bessel_i1(kappa);
}

double log_cosh(double x) {
  const double a = std::abs(x);
  return a + std::log1p(std::exp(-2.0 * a)) - kLog2;
}

double log_theta(const Eigen::Quaterniond& q, const Eigen::Quaterniond& mu, double kappa) {
  check_kappa(kappa, "log_theta");
  const double d = mu.coeffs().dot(q.coeffs());  // Eq. 5: μ_qᵀq over (x, y, z, w)
  return log_c4(kappa) + log_cosh(kappa * d);
}

double mean_resultant_length(double kappa) {
  check_kappa(kappa, "mean_resultant_length");
  return std::exp(detail::log_bessel_i_scaled(2, kappa) - detail::log_bessel_i_scaled(1, kappa));
}

Eigen::Quaterniond sample_theta(const Eigen::Quaterniond& mu, double kappa, Rng& rng) {
  check_kappa(kappa, "sample_theta");
  // Wood (1994), "Simulation of the von Mises–Fisher distribution", for S^{m−1}, m = 4.
  constexpr double m1 = 3.0;  // m − 1
  const double b = m1 / (2.0 * kappa + std::sqrt(4.0 * kappa * kappa + m1 * m1));  // stable form
  const double one_minus_x0 = 2.0 * b / (1.0 + b);                                 // 1 − x0
  const double x0 = (1.0 - b) / (1.0 + b);
  const double log_one_minus_x0_sq = std::log(one_minus_x0) + std::log1p(x0);     // log(1 − x0²)
  double w = 1.0, one_minus_w = 0.0;
  for (;;) {
    // Z ~ Beta(3/2, 3/2) as a ratio of two Gamma(3/2) = χ²_3 / 2 variates.
    double g1 = 0.0, g2 = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double a = rng.normal(), c = rng.normal();
      g1 += a * a;
      g2 += c * c;
    }
    const double z = g1 / (g1 + g2);
    const double denom = 1.0 - (1.0 - b) * z;
    one_minus_w = 2.0 * b * z / denom;  // 1 − W without cancellation near W = 1
    w = (1.0 - (1.0 + b) * z) / denom;
    const double u = rng.uniform();
    // Accept if κW + (m−1) log(1 − x0 W) − c ≥ log U, with c = κ x0 + (m−1) log(1 − x0²),
    // rearranged as κ(W − x0) + (m−1) log((1 − x0 W)/(1 − x0²)).
    const double one_minus_x0w = one_minus_x0 + x0 * one_minus_w;
    const double lhs = kappa * (one_minus_x0 - one_minus_w) + m1 * (std::log(one_minus_x0w) - log_one_minus_x0_sq);
    if (u > 0.0 && lhs >= std::log(u)) break;
  }
  // A uniform direction on S^2 for the tangent part.
  const Eigen::Vector3d v = rng.unit_vector();
  const double s = std::sqrt(std::max(0.0, one_minus_w * (1.0 + w)));
  const Eigen::Quaterniond delta(w, s * v.x(), s * v.y(), s * v.z());
  Eigen::Quaterniond q = (mu * delta).normalized();
  if (rng.bits() & 1u) q.coeffs() = -q.coeffs();  // the antipodal partner
  return q;
}

double log_gaussian_normaliser(int dimension, double sigma) {
  if (dimension < 1) throw std::invalid_argument("log_gaussian: dimension must be >= 1, got " + std::to_string(dimension));
  if (!(sigma > 0.0) || !std::isfinite(sigma))
    throw std::invalid_argument("log_gaussian: sigma must be positive and finite, got " + number(sigma));
  return -0.5 * dimension * (kLog2Pi + 2.0 * std::log(sigma));
}

double log_gaussian(double squared_distance, int dimension, double sigma) {
  const double c = log_gaussian_normaliser(dimension, sigma);
  if (!(squared_distance >= 0.0))
    throw std::invalid_argument("log_gaussian: squared distance must be >= 0, got " + number(squared_distance));
  return c - squared_distance / (2.0 * sigma * sigma);
}

}  // namespace basin::density

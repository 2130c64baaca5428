// basin/density/samplers.hpp — exact samplers with few random draws, for Monte Carlo work
// that draws millions of kernels (the query densities of Alg. 1, infer/query_density.hpp).
//
// They draw the same distributions as Rng::normal, Rng::unit_vector and sample_theta
// (kernels.hpp), from fewer and cheaper draws of the same Rng, so their streams differ from
// those functions'. Those keep their streams: demonstrations, learning, the annealing and
// the trials use them and do not change.
//
//   sample_standard_normal   N(0, 1) by the ziggurat (Marsaglia & Tsang 2000, 256 layers):
//                            one 64-bit draw in 98.5 % of calls (53 bits for the abscissa,
//                            8 for the layer, 1 for the sign); the wedge test costs one more
//                            uniform and an exp, the tail beyond r = 3.654 two logs. The
//                            layers are computed once from r (v = r f(r) + ∫_r^∞ f, f(x) =
//                            e^{−x²/2}); the top layer's area equals v to 1e-12 (tested), so
//                            the distribution is N(0, 1) up to that rounding.
//   sample_beta_three_halves Beta(3/2, 3/2) as (1 + X)/2, X the first coordinate of a point
//                            uniform in the unit disc (density of X ∝ √(1 − x²)): two
//                            uniforms per try, accepted with probability π/4.
//   sample_unit_vector       uniform on S² by Marsaglia (1972): (a, b) uniform in the disc,
//                            s = a² + b², (2a√(1−s), 2b√(1−s), 1 − 2s); two uniforms per try.
//   ThetaSampler             Θ(· | μ, κ) (Eq. 5) by Wood's (1994) algorithm as sample_theta,
//                            with its κ constants computed once, Beta(3/2, 3/2) from the disc
//                            and the tangent direction from sample_unit_vector.
//   FeatureSampler           a sample of a FeatureDensity (as FeatureDensity::sample): a
//                            kernel by weight (binary search in running sums held here), then
//                            its Gaussian position (ziggurat), Θ orientation (ThetaSampler)
//                            and Gaussian descriptor.
//
// All are deterministic given the Rng's state. Thread-safe: the samplers are immutable.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "basin/core/pose.hpp"
#include "basin/core/rng.hpp"
#include "basin/density/kde.hpp"

namespace basin::density {

/// xoshiro256++ (Blackman & Vigna 2018), written here: a 64-bit generator with 256 bits of
/// state, several times cheaper per draw than std::mt19937_64, for the samplers below. Its
/// state is four SplitMix64 outputs of one draw from an Rng, so a stream is a pure function
/// of that Rng's state (and takes one number from it). Same interface as Rng's raw draws.
class FastRng {
 public:
  explicit FastRng(Rng& parent) {
    std::uint64_t x = parent.bits();
    for (std::uint64_t& word : s_) word = splitmix64(x += 0x9E3779B97F4A7C15ULL);
  }
  std::uint64_t bits() {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1), 53 random bits (as Rng::uniform).
  double uniform() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

namespace detail {
/// The ziggurat's layers: layer i covers [0, x[i]) × [f(x[i]), f(x[i+1])) (f(x) = e^{−x²/2}),
/// x[1] = r, x[0] = v / f(r) (the base layer with the tail), x[256] = 0; f[i] = f(x[i]).
struct ZigguratTables {
  static constexpr int kLayers = 256;
  std::array<double, kLayers + 1> x, f;
  double r = 0.0, v = 0.0;
  double top_area = 0.0;  ///< x[255] (1 − f(x[255])): v if the layers close
};
const ZigguratTables& ziggurat_tables();
}  // namespace detail

/// A standard normal by the ziggurat (header comment). G: Rng or FastRng.
template <class G>
double sample_standard_normal(G& rng) {
  static const detail::ZigguratTables& t = detail::ziggurat_tables();
  for (;;) {
    const std::uint64_t bits = rng.bits();
    const int i = static_cast<int>(bits & 0xFFu);  // the layer
    const bool negative = (bits >> 8) & 1u;
    const double z = static_cast<double>(bits >> 11) * 0x1.0p-53 * t.x[i];
    if (z < t.x[i + 1]) return negative ? -z : z;  // inside the layer's rectangle under f
    if (i == 0) {
      // The tail beyond r (Marsaglia 1964): x = −log(U1)/r, y = −log(U2) until 2y > x².
      double x, y;
      do {
        x = -std::log1p(-rng.uniform()) / t.r;
        y = -std::log1p(-rng.uniform());
      } while (y + y <= x * x);
      return negative ? -(t.r + x) : t.r + x;
    }
    // The wedge between f(x[i]) and f(x[i+1]): a uniform height under f(z)?
    if (t.f[i] + rng.uniform() * (t.f[i + 1] - t.f[i]) < std::exp(-0.5 * z * z)) return negative ? -z : z;
  }
}

/// Z ~ Beta(3/2, 3/2) on (0, 1) (header comment).
template <class G>
double sample_beta_three_halves(G& rng) {
  for (;;) {
    const double a = 2.0 * rng.uniform() - 1.0, b = 2.0 * rng.uniform() - 1.0;
    if (a * a + b * b < 1.0) return 0.5 * (1.0 + a);
  }
}

/// A uniform direction on S² (header comment).
template <class G>
Eigen::Vector3d sample_unit_vector(G& rng) {
  for (;;) {
    const double a = 2.0 * rng.uniform() - 1.0, b = 2.0 * rng.uniform() - 1.0;
    const double s = a * a + b * b;
    if (s >= 1.0) continue;
    const double t = 2.0 * std::sqrt(1.0 - s);
    return Eigen::Vector3d(a * t, b * t, 1.0 - 2.0 * s);
  }
}

/// Θ(· | μ, κ) of Eq. 5 for one κ (header comment). κ > 0 and finite, else
/// std::invalid_argument.
class ThetaSampler {
 public:
  explicit ThetaSampler(double kappa);
  double kappa() const { return kappa_; }
  /// A sample of Θ(· | μ, κ), μ a unit quaternion; either sign with probability ½.
  template <class G>
  Eigen::Quaterniond sample(const Eigen::Quaterniond& mu, G& rng) const {
    double w, one_minus_w;
    sample_height(rng, &w, &one_minus_w);
    const Eigen::Vector3d v = sample_unit_vector(rng);
    const double s = std::sqrt(std::max(0.0, one_minus_w * (1.0 + w)));
    const Eigen::Quaterniond delta(w, s * v.x(), s * v.y(), s * v.z());
    Eigen::Quaterniond q = (mu * delta).normalized();
    if (rng.bits() & 1u) q.coeffs() = -q.coeffs();  // the antipodal partner
    return q;
  }
  /// The vMF "height" W = μᵀq of the single vMF on S³ (before the random sign), and 1 − W
  /// without cancellation: Wood's rejection step. The acceptance test κ(W − x0) + 3 log((1 −
  /// x0 W)/(1 − x0²)) ≥ log U is first tried with log t ≥ 1 − 1/t on the left and
  /// log U ≤ U − 1 on the right (a squeeze: it accepts only what the exact test accepts),
  /// so most draws take no logarithm.
  template <class G>
  void sample_height(G& rng, double* w, double* one_minus_w) const {
    for (;;) {
      const double z = sample_beta_three_halves(rng);
      const double denom = 1.0 - (1.0 - b_) * z;
      const double omw = 2.0 * b_ * z / denom;  // 1 − W without cancellation near W = 1
      const double u = rng.uniform();
      const double one_minus_x0w = one_minus_x0_ + x0_ * omw;
      const double linear = kappa_ * (one_minus_x0_ - omw);
      const bool accept = linear + 3.0 * (1.0 - one_minus_x0_sq_ / one_minus_x0w) >= u - 1.0 ||
                          (u > 0.0 && linear + 3.0 * (std::log(one_minus_x0w) - log_one_minus_x0_sq_) >= std::log(u));
      if (accept) {
        *one_minus_w = omw;
        *w = (1.0 - (1.0 + b_) * z) / denom;
        return;
      }
    }
  }

 private:
  double kappa_, b_, x0_, one_minus_x0_, one_minus_x0_sq_, log_one_minus_x0_sq_;
};

/// Samples of a FeatureDensity (header comment). Refers to `density`, which must outlive it.
class FeatureSampler {
 public:
  explicit FeatureSampler(const FeatureDensity& density);
  /// The kernel index for a uniform u in [0, 1): the first whose running weight exceeds u·Σ.
  std::size_t pick(double u) const;
  template <class G>
  Feature sample(G& rng) const {
    const Feature& c = density_.kernels()[pick(rng.uniform())];
    const Bandwidth& bw = density_.bandwidth();
    Feature x;
    const double n0 = sample_standard_normal(rng), n1 = sample_standard_normal(rng), n2 = sample_standard_normal(rng);
    x.pose.position = c.pose.position + bw.position * Eigen::Vector3d(n0, n1, n2);
    x.pose.rotation = theta_.sample(c.pose.rotation, rng);
    const double d0 = sample_standard_normal(rng), d1 = sample_standard_normal(rng);
    x.r = c.r + bw.descriptor * Eigen::Vector2d(d0, d1);
    return x;
  }

 private:
  const FeatureDensity& density_;
  std::vector<double> cumulative_;  // running sums of the weights
  ThetaSampler theta_;
};

}  // namespace basin::density

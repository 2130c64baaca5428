// Oracles for samplers.hpp: each sampler against its analytic distribution at fixed seeds —
// moments, and the Kolmogorov–Smirnov distance to the exact CDF (closed form, or numeric
// integration for the vMF height), with the threshold of a 0.1 % test (1.95/√n), so that a
// sampler of another distribution fails by an order of magnitude; the ziggurat's layers;
// FastRng's seeding; the feature sampler's kernel choice against the weights.
#include <gtest/gtest.h>

#include "theta_moments.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "basin/density/kernels.hpp"
#include "basin/density/samplers.hpp"
#include "quadrature.hpp"

namespace basin::density {
namespace {

using testing::composite_gauss;
using testing::kPi;

/// sup |F_n − F| of the sorted sample `x` against the CDF `cdf`.
double ks_distance(std::vector<double> x, const std::function<double(double)>& cdf) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, f - i / n, (i + 1) / n - f});
  }
  return d;
}

double ks_threshold(std::size_t n) { return 1.95 / std::sqrt(static_cast<double>(n)); }

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(Ziggurat, LayersCloseWithEqualAreas) {
  const detail::ZigguratTables& t = detail::ziggurat_tables();
  const auto f = [](double x) { return std::exp(-0.5 * x * x); };
  EXPECT_EQ(t.x[1], t.r);
  EXPECT_EQ(t.x[256], 0.0);
  EXPECT_NEAR(t.top_area, t.v, 1e-12 * t.v) << "the recursion's last layer has the area of the others";
  for (int i = 1; i < 255; ++i) {
    ASSERT_GT(t.x[i], t.x[i + 1]);
    EXPECT_NEAR(t.x[i] * (f(t.x[i + 1]) - f(t.x[i])), t.v, 1e-12 * t.v) << i;
  }
  // The base layer: the rectangle [0, r) × [0, f(r)) and the tail.
  EXPECT_NEAR(t.x[0] * f(t.r), t.r * f(t.r) + std::sqrt(kPi / 2) * std::erfc(t.r / std::sqrt(2.0)), 1e-15);
}

template <class G>
void check_normal(G rng, const char* what) {
  const std::size_t n = 400000;
  std::vector<double> x(n);
  double m1 = 0, m2 = 0, m4 = 0;
  std::size_t tail = 0;
  // Bands of |z| up to r (each sampled through several layers' wedges) against their exact
  // mass: a wedge test accepting too much or too little shows here as a relative error of
  // up to ~15 % in the outer bands.
  const std::vector<double> edges = {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, detail::ziggurat_tables().r};
  std::vector<std::size_t> band(edges.size() - 1, 0);
  for (double& v : x) {
    v = sample_standard_normal(rng);
    for (std::size_t b = 0; b + 1 < edges.size(); ++b) band[b] += std::abs(v) >= edges[b] && std::abs(v) < edges[b + 1];
    m1 += v;
    m2 += v * v;
    m4 += v * v * v * v;
    tail += std::abs(v) > detail::ziggurat_tables().r;
  }
  m1 /= n;
  m2 /= n;
  m4 /= n;
  EXPECT_NEAR(m1, 0.0, 5.0 / std::sqrt(double(n))) << what;
  EXPECT_NEAR(m2, 1.0, 5.0 * std::sqrt(2.0 / n)) << what;
  EXPECT_NEAR(m4, 3.0, 5.0 * std::sqrt(96.0 / n)) << what;
  // The tail beyond r (its own branch): P = erfc(r/√2) ≈ 2.6e-4.
  const double p = std::erfc(detail::ziggurat_tables().r / std::sqrt(2.0));
  EXPECT_NEAR(tail / double(n), p, 5.0 * std::sqrt(p / n)) << what;
  EXPECT_LT(ks_distance(x, normal_cdf), ks_threshold(n)) << what;
  for (std::size_t b = 0; b + 1 < edges.size(); ++b) {
    const double q = std::erfc(edges[b] / std::sqrt(2.0)) - std::erfc(edges[b + 1] / std::sqrt(2.0));
    EXPECT_NEAR(band[b] / double(n), q, 5.0 * std::sqrt(q * (1 - q) / n)) << what << " band " << b;
  }
  // The tail's shape: conditional on |z| > r, P(|z| > r + 0.5 | |z| > r).
  std::vector<double> beyond;
  for (int i = 0; beyond.size() < 4000; ++i) {
    const double v = std::abs(sample_standard_normal(rng));
    if (v > detail::ziggurat_tables().r) beyond.push_back(v);
  }
  const double r = detail::ziggurat_tables().r;
  const auto tail_cdf = [r](double v) { return 1.0 - std::erfc(v / std::sqrt(2.0)) / std::erfc(r / std::sqrt(2.0)); };
  EXPECT_LT(ks_distance(beyond, tail_cdf), ks_threshold(beyond.size())) << what;
}

TEST(Ziggurat, StandardNormalMomentsAndCdf) {
  check_normal(Rng(1), "Rng");
  Rng parent(2);
  check_normal(FastRng(parent), "FastRng");
}

TEST(BetaThreeHalves, MomentsAndCdf) {
  Rng parent(3);
  FastRng rng(parent);
  const std::size_t n = 400000;
  std::vector<double> z(n);
  double m1 = 0, m2 = 0;
  for (double& v : z) {
    v = sample_beta_three_halves(rng);
    ASSERT_GT(v, 0.0);
    ASSERT_LT(v, 1.0);
    m1 += v;
    m2 += (v - 0.5) * (v - 0.5);
  }
  m1 /= n;
  m2 /= n;
  // Beta(a, b): mean a/(a+b) = 1/2, variance ab/((a+b)²(a+b+1)) = 1/16; E(z−½)⁴ = 3/128.
  EXPECT_NEAR(m1, 0.5, 5.0 * 0.25 / std::sqrt(double(n)));
  EXPECT_NEAR(m2, 1.0 / 16, 5.0 * std::sqrt((3.0 / 128 - 1.0 / 256) / n));
  // CDF: z = (1 + x)/2 with density ∝ √(1 − x²): F = ½ + (x√(1 − x²) + asin x)/π.
  const auto cdf = [](double v) {
    const double x = 2 * v - 1;
    return 0.5 + (x * std::sqrt(1 - x * x) + std::asin(x)) / kPi;
  };
  EXPECT_LT(ks_distance(z, cdf), ks_threshold(n));
  // A uniform (Beta(1, 1)) sample of the same size fails the same test.
  std::vector<double> u(n);
  for (double& v : u) v = rng.uniform();
  EXPECT_GT(ks_distance(u, cdf), 10 * ks_threshold(n));
}

TEST(UnitVector, UniformOnTheSphere) {
  Rng parent(4);
  FastRng rng(parent);
  const std::size_t n = 200000;
  std::vector<double> z(n), phi(n);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d v = sample_unit_vector(rng);
    ASSERT_NEAR(v.norm(), 1.0, 1e-14);
    mean += v;
    second += v * v.transpose();
    z[i] = v.z();
    phi[i] = std::atan2(v.y(), v.x());
  }
  mean /= n;
  second /= n;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(mean[a], 0.0, 5.0 / std::sqrt(3.0 * n));
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(second(a, b), a == b ? 1.0 / 3 : 0.0, 0.005);
  }
  // Archimedes: z uniform on [−1, 1]; the azimuth uniform on (−π, π].
  EXPECT_LT(ks_distance(z, [](double v) { return 0.5 * (v + 1); }), ks_threshold(n));
  EXPECT_LT(ks_distance(phi, [](double v) { return (v + kPi) / (2 * kPi); }), ks_threshold(n));
}

/// CDF of 1 − w for the vMF height w = μᵀq on S³ (density of w ∝ e^{κw} √(1 − w²) on
/// [−1, 1]; of s = 1 − w ∝ e^{−κs} √(s(2 − s)) on [0, 2]), by Gauss–Legendre quadrature
/// between 3 001 nodes spaced geometrically from s = 1e-12 to 2, interpolated linearly.
std::function<double(double)> gap_cdf(double kappa) {
  const int m = 3000;
  std::vector<double> s(m + 2, 0.0), G(m + 2, 0.0);
  for (int i = 0; i <= m; ++i) s[i + 1] = 1e-12 * std::pow(2e12, double(i) / m);
  const auto f = [kappa](double v) { return std::exp(-kappa * v) * std::sqrt(std::max(0.0, v * (2 - v))); };
  for (int i = 1; i <= m + 1; ++i) {
    double sum = 0;
    for (const auto& [x, h] : testing::gauss_legendre(8, s[i - 1], s[i])) sum += h * f(x);
    G[i] = G[i - 1] + sum;
  }
  for (double& v : G) v /= G.back();
  return [s, G](double v) {
    if (v <= 0) return 0.0;
    if (v >= s.back()) return 1.0;
    const std::size_t j = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), v) - s.begin());
    const double t = (v - s[j - 1]) / (s[j] - s[j - 1]);
    return G[j - 1] + t * (G[j] - G[j - 1]);
  };
}

/// E|μᵀq| under Θ by 1-D quadrature (as test_kernels.cpp): with w = 1 − t².
double expected_abs_dot(double kappa) {
  std::vector<double> breaks = {0.0};
  for (int k = 8; k >= 0; --k) breaks.push_back(std::pow(10.0, -0.5 * k));
  double num = 0, den = 0;
  for (const auto& [t, h] : composite_gauss(breaks, 2, 24)) {
    const double u = t * t;
    const double f = std::exp(-kappa * u) * (1 + std::exp(-2 * kappa * (1 - u))) * t * std::sqrt(2 - u) * 2 * t;
    num += h * (1 - u) * f;
    den += h * f;
  }
  return num / den;
}

TEST(ThetaSampler, HeightCdfAndMeanAbsDot) {
  const Eigen::Quaterniond mu = Eigen::Quaterniond(0.4, 0.1, -0.8, 0.3).normalized();
  for (double kappa : {0.5, 5.0, 20.0, 200.0, 2000.0}) {
    Rng parent(5);
    FastRng rng(parent);
    const ThetaSampler theta(kappa);
    const std::size_t n = 100000;
    std::vector<double> gaps(n);
    for (double& g : gaps) {
      double w, omw;
      theta.sample_height(rng, &w, &omw);
      ASSERT_NEAR(w, 1 - omw, 1e-12);
      g = omw;
    }
    EXPECT_LT(ks_distance(gaps, gap_cdf(kappa)), ks_threshold(n)) << "kappa=" << kappa;
    // The same test fails for the height at another κ (the test can tell them apart).
    EXPECT_GT(ks_distance(gaps, gap_cdf(1.2 * kappa)), ks_threshold(n)) << "kappa=" << kappa;
    const testing::ThetaMoments m = testing::theta_moments(mu, n, [&] { return theta.sample(mu, rng); });
    ASSERT_LE(m.worst_norm_error, 1e-12);
    const double expect = expected_abs_dot(kappa);
    EXPECT_NEAR(m.mean_abs, expect, 0.01 * expect) << "kappa=" << kappa;
    EXPECT_NEAR(m.mean_gap, 1 - expect, 0.02 * (1 - expect)) << "kappa=" << kappa;
    EXPECT_NEAR(m.positive, 0.5, 0.006) << "both antipodes";
    const double avg = m.second.mean();
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.second[a], avg, 0.03 * avg) << "kappa=" << kappa << " axis " << a;
  }
  EXPECT_THROW(ThetaSampler(0.0), std::invalid_argument);
  EXPECT_THROW(ThetaSampler(NAN), std::invalid_argument);
}

TEST(ThetaSampler, SameDistributionAsSampleTheta) {
  // The two samplers' heights at κ = 50: the same distribution (two-sample KS, 0.1 %).
  const Eigen::Quaterniond mu = Eigen::Quaterniond::Identity();
  Rng old_rng(6), parent(7);
  FastRng rng(parent);
  const ThetaSampler theta(50.0);
  const std::size_t n = 50000;
  std::vector<double> a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = std::abs(sample_theta(mu, 50.0, old_rng).w());
    b[i] = std::abs(theta.sample(mu, rng).w());
  }
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  double d = 0;
  std::size_t i = 0, j = 0;
  while (i < n && j < n) {
    if (a[i] <= b[j]) ++i; else ++j;
    d = std::max(d, std::abs(double(i) - double(j)) / n);
  }
  EXPECT_LT(d, 1.95 * std::sqrt(2.0 / n));
}

TEST(FastRng, APureFunctionOfTheParentsStateTakingOneNumber) {
  Rng a(9), b(9), c(10);
  FastRng fa(a), fb(b), fc(c);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = fa.bits();
    ASSERT_EQ(x, fb.bits());
    differs |= x != fc.bits();
  }
  EXPECT_TRUE(differs);
  Rng d(9);
  d.bits();
  EXPECT_EQ(a.bits(), d.bits()) << "the parent advanced by one draw";
  // Uniforms in [0, 1) with their mean.
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = fa.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 5 * std::sqrt(1.0 / 12 / 100000));
}

TEST(FeatureSampler, KernelsByWeightAndTheirSpread) {
  std::vector<Feature> k(4);
  for (int j = 0; j < 4; ++j) {
    k[j].pose = Pose(Eigen::Vector3d(j, 0, 0), Eigen::Quaterniond::Identity());
    k[j].r = Eigen::Vector2d(10.0 * j, -5.0 * j);
  }
  Bandwidth bw;
  bw.position = 0.01;
  bw.kappa = 100;
  bw.descriptor = 2.0;
  const std::vector<double> w = {1.0, 0.0, 3.0, 6.0};
  const FeatureDensity density(k, w, bw);
  const FeatureSampler sampler(density);
  EXPECT_EQ(sampler.pick(0.0), 0u);
  EXPECT_EQ(sampler.pick(0.1), 2u) << "never the zero-weight kernel";
  EXPECT_EQ(sampler.pick(std::nextafter(1.0, 0.0)), 3u);
  Rng parent(11);
  FastRng rng(parent);
  const int n = 100000;
  std::vector<int> count(4, 0);
  std::vector<double> r0;
  for (int i = 0; i < n; ++i) {
    const Feature x = sampler.sample(rng);
    const int j = static_cast<int>(std::lround(x.pose.position.x()));
    ++count[j];
    if (j == 3) r0.push_back(x.r.x() - 30.0);
    ASSERT_NEAR(x.pose.rotation.norm(), 1.0, 1e-12);
  }
  for (int j = 0; j < 4; ++j)
    EXPECT_NEAR(count[j] / double(n), w[j] / 10.0, 5 * std::sqrt(0.25 / n)) << j;
  EXPECT_LT(ks_distance(r0, [](double v) { return normal_cdf(v / 2.0); }), ks_threshold(r0.size()));
}

}  // namespace
}  // namespace basin::density

// Oracles for kde.hpp: Monte Carlo integration with a proposal written here (importance
// sampling), brute-force sums over kernels written here from the tested kernel functions,
// analytic conditional weights with a chi-square test at a fixed seed, quadrature for the
// vector density, and the documented truncation bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include "basin/core/log_math.hpp"
#include "basin/density/kde.hpp"
#include "basin/density/kde_eval.hpp"
#include "basin/density/kernels.hpp"

namespace basin::density {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Quaterniond random_rotation(Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized();
}

Eigen::Vector3d uniform_box(Rng& rng, double lo, double hi) {
  return Eigen::Vector3d(rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi));
}

std::vector<Feature> random_features(int k, Rng& rng, double box = 0.1, double descriptor_range = 20.0) {
  std::vector<Feature> out(k);
  for (auto& f : out) {
    f.pose = Pose(uniform_box(rng, 0.0, box), random_rotation(rng));
    f.r = Eigen::Vector2d(rng.uniform(-descriptor_range, descriptor_range), rng.uniform(-descriptor_range, descriptor_range));
  }
  return out;
}

std::vector<double> random_weights(int k, Rng& rng) {
  std::vector<double> w(k);
  for (auto& x : w) x = rng.uniform(0.1, 1.0);
  return w;
}

/// Kernels on a sphere of radius `radius` (a surface, like an object model's).
std::vector<Pose> sphere_poses(int k, double radius, Rng& rng) {
  std::vector<Pose> out(k);
  for (auto& s : out) {
    Eigen::Vector3d n = rng.normal_vector<3>();
    s = Pose(radius * n.normalized(), random_rotation(rng));
  }
  return out;
}

/// Brute force over every kernel of Eq. 18 with the tested kernel functions, truncated when
/// cutoff_sigmas > 0.
double brute_log_pdf(const PoseDensity& d, const Pose& s, double cutoff_sigmas) {
  std::vector<double> terms;
  const double sigma = d.sigma_position();
  for (std::size_t j = 0; j < d.size(); ++j) {
    const double d2 = (s.position - d.kernels()[j].position).squaredNorm();
    if (cutoff_sigmas > 0 && d2 > std::pow(cutoff_sigmas * sigma, 2)) continue;
    terms.push_back(std::log(d.weights()[j]) + log_gaussian(d2, 3, sigma) +
                    log_theta(s.rotation, d.kernels()[j].rotation, d.kappa()));
  }
  return log_sum_exp(terms);
}

double brute_log_pdf(const FeatureDensity& d, const Feature& x, double cutoff_sigmas) {
  std::vector<double> terms;
  const Bandwidth& bw = d.bandwidth();
  for (std::size_t j = 0; j < d.size(); ++j) {
    const Feature& c = d.kernels()[j];
    const double d2 = (x.pose.position - c.pose.position).squaredNorm();
    if (cutoff_sigmas > 0 && d2 > std::pow(cutoff_sigmas * bw.position, 2)) continue;
    terms.push_back(std::log(d.weights()[j]) + log_gaussian(d2, 3, bw.position) +
                    log_theta(x.pose.rotation, c.pose.rotation, bw.kappa) +
                    log_gaussian((x.r - c.r).squaredNorm(), 2, bw.descriptor));  // Eq. 4
  }
  return log_sum_exp(terms);
}

/// Equal logs; `scale` is the size of the largest term added (κ for log Θ), which sets the
/// rounding of a log-domain sum.
void expect_same_log(double got, double expect, const std::string& what, double scale = 1.0) {
  if (expect == -kInf) {
    EXPECT_EQ(got, -kInf) << what;
  } else {
    EXPECT_NEAR(got, expect, 1e-12 * std::max({1.0, std::abs(expect), 1e-3 * scale})) << what;
  }
}

/// Mean and standard error of exp(log_values).
struct Estimate {
  double mean, stderr_;
};
Estimate mean_of_exp(const std::vector<double>& log_values) {
  double s = 0, s2 = 0;
  for (double v : log_values) {
    const double x = std::exp(v);
    s += x;
    s2 += x * x;
  }
  const double n = static_cast<double>(log_values.size());
  const double mean = s / n;
  return {mean, std::sqrt(std::max(0.0, s2 / n - mean * mean) / n)};
}

// ---------------------------------------------------------------------------------------
// Normalisation by importance sampling. Proposal g: a kernel chosen uniformly (not by
// weight), position N(p_j, (1.5σ_p)²), orientation uniform on S^3 (density 1/(2π²)),
// descriptor N(r_j, (1.5σ_r)²). Its density is computed here, by brute force.

struct Proposal {
  std::vector<Feature> centres;
  double sp, sr;
  bool with_descriptor;

  Feature draw(Rng& rng) const {
    const Feature& c = centres[rng.index(centres.size())];
    Feature x;
    x.pose.position = c.pose.position + sp * rng.normal_vector<3>();
    x.pose.rotation = random_rotation(rng);
    x.r = c.r + sr * rng.normal_vector<2>();
    return x;
  }
  double log_density(const Feature& x) const {
    std::vector<double> terms;
    for (const Feature& c : centres) {
      double t = log_gaussian((x.pose.position - c.pose.position).squaredNorm(), 3, sp);
      if (with_descriptor) t += log_gaussian((x.r - c.r).squaredNorm(), 2, sr);
      terms.push_back(t);
    }
    return log_sum_exp(terms) - std::log(static_cast<double>(centres.size())) - std::log(2 * kPi * kPi);
  }
};

TEST(FeatureDensity, IntegratesToOne) {
  Rng rng(11);
  const Bandwidth bw{0.01, 3.0, 2.0};
  const auto kernels = random_features(12, rng);
  const FeatureDensity density(kernels, random_weights(12, rng), bw, Truncation{0.0});
  const Proposal g{kernels, 1.5 * bw.position, 1.5 * bw.descriptor, true};
  std::vector<double> ratios;
  for (int i = 0; i < 200000; ++i) {
    const Feature x = g.draw(rng);
    ratios.push_back(density.log_pdf(x) - g.log_density(x));
  }
  const Estimate e = mean_of_exp(ratios);
  EXPECT_LT(e.stderr_, 0.005);
  EXPECT_NEAR(e.mean, 1.0, 4 * e.stderr_);
}

TEST(PoseDensity, IntegratesToOne) {
  Rng rng(12);
  std::vector<Feature> centres = random_features(10, rng);
  std::vector<Pose> poses;
  for (const auto& f : centres) poses.push_back(f.pose);
  for (double cutoff : {0.0, 5.0}) {
    const PoseDensity density(poses, random_weights(10, rng), 0.01, 5.0, Truncation{cutoff});
    const Proposal g{centres, 0.015, 1.0, false};
    std::vector<double> ratios;
    for (int i = 0; i < 100000; ++i) {
      const Feature x = g.draw(rng);
      ratios.push_back(density.log_pdf(x.pose) - g.log_density(x));
    }
    const Estimate e = mean_of_exp(ratios);
    EXPECT_LT(e.stderr_, 0.005);
    EXPECT_NEAR(e.mean, 1.0, 4 * e.stderr_) << "cutoff " << cutoff;
  }
}

TEST(FeatureDensity, MarginalIsTheSumOfDescriptorGaussians) {
  Rng rng(13);
  const Bandwidth bw{0.01, 3.0, 8.0};
  const auto kernels = random_features(15, rng);
  const auto weights = random_weights(15, rng);
  const FeatureDensity density(kernels, weights, bw, Truncation{0.0});
  double total_w = 0;
  for (double w : weights) total_w += w;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d r(rng.uniform(-25, 25), rng.uniform(-25, 25));
    double direct = 0;  // Eq. 8
    for (int j = 0; j < 15; ++j)
      direct += weights[j] / total_w * std::exp(-(r - kernels[j].r).squaredNorm() / (2 * 64.0)) / (2 * kPi * 64.0);
    EXPECT_NEAR(density.log_marginal_descriptor(r), std::log(direct), 1e-12);
  }
  // And it is the integral of the joint over (p, q) (Eq. 7), by importance sampling.
  const Eigen::Vector2d r = kernels[3].r + Eigen::Vector2d(1.0, -2.0);
  const Proposal g{kernels, 0.015, 1.0, false};
  std::vector<double> ratios;
  for (int i = 0; i < 200000; ++i) {
    Feature x = g.draw(rng);
    x.r = r;
    ratios.push_back(density.log_pdf(x) - g.log_density(x));
  }
  const Estimate e = mean_of_exp(ratios);
  const double marginal = std::exp(density.log_marginal_descriptor(r));
  EXPECT_LT(e.stderr_, 0.01 * marginal);
  EXPECT_NEAR(e.mean, marginal, 4 * e.stderr_);
}

TEST(VectorDensity, IntegratesToOneOnAGrid) {
  Rng rng(14);
  std::vector<Eigen::VectorXd> centres;
  for (int j = 0; j < 5; ++j) centres.push_back(Eigen::Vector2d(rng.uniform(0, 1), rng.uniform(0, 1)));
  const VectorDensity density(centres, random_weights(5, rng), 0.3);
  const double h = 0.01;
  double total = 0;
  for (double x = -2.5 + h / 2; x < 3.5; x += h)
    for (double y = -2.5 + h / 2; y < 3.5; y += h) total += std::exp(density.log_pdf(Eigen::VectorXd(Eigen::Vector2d(x, y))));
  EXPECT_NEAR(total * h * h, 1.0, 1e-6);
}

TEST(VectorDensity, MatchesDirectMixture) {
  Rng rng(15);
  std::vector<Eigen::VectorXd> centres;
  for (int j = 0; j < 4; ++j) centres.push_back(Eigen::VectorXd::Random(19));
  const std::vector<double> w = {1, 2, 3, 4};
  const VectorDensity density(centres, w, 0.2);
  for (int i = 0; i < 10; ++i) {
    const Eigen::VectorXd x = centres[i % 4] + 0.1 * Eigen::VectorXd::Random(19);
    double direct = 0;  // Eq. 17 with normalised weights
    for (int j = 0; j < 4; ++j)
      direct += w[j] / 10.0 * std::exp(-(x - centres[j]).squaredNorm() / (2 * 0.04)) * std::pow(2 * kPi * 0.04, -9.5);
    EXPECT_NEAR(density.log_pdf(x), std::log(direct), 1e-11);
  }
  // Far away: no underflow to −∞ in the log domain.
  const Eigen::VectorXd far = Eigen::VectorXd::Constant(19, 50.0);
  EXPECT_TRUE(std::isfinite(density.log_pdf(far)));
}

// ---------------------------------------------------------------------------------------
// Conditional sampling (Eq. 10) and sampling by weight: chi-square at fixed seeds.

/// Pearson's statistic; every expected count here is ≥ 5.
double chi_square(const std::vector<int>& observed, const std::vector<double>& probability, int n) {
  double chi2 = 0;
  for (std::size_t j = 0; j < observed.size(); ++j) {
    const double e = probability[j] * n;
    EXPECT_GE(e, 5.0);
    chi2 += (observed[j] - e) * (observed[j] - e) / e;
  }
  return chi2;
}

// χ²_7 at p = 0.001.
constexpr double kChi2Critical7 = 24.32;

std::vector<Feature> features_on_a_line(Rng& rng) {
  // Positions 1 m apart (≫ σ_p), so a sample's kernel is the nearest one.
  std::vector<Feature> k(8);
  for (int j = 0; j < 8; ++j) {
    k[j].pose = Pose(Eigen::Vector3d(j, 0, 0), random_rotation(rng));
    k[j].r = Eigen::Vector2d(0.8 * j, -0.4 * j);
  }
  return k;
}

TEST(FeatureDensity, ConditionalSamplingPicksKernelsByAnalyticWeights) {
  Rng rng(21);
  const auto kernels = features_on_a_line(rng);
  const std::vector<double> w = {1, 2, 1, 3, 2, 1, 2, 1};
  const Bandwidth bw{0.005, 200, 1.5};
  const FeatureDensity density(kernels, w, bw);
  const Eigen::Vector2d r(3.2, -1.1);
  std::vector<double> analytic(8);
  double total = 0;
  for (int j = 0; j < 8; ++j) total += analytic[j] = w[j] * std::exp(-(r - kernels[j].r).squaredNorm() / (2 * 1.5 * 1.5));
  for (double& a : analytic) a /= total;
  const auto cw = density.conditional_weights(r);
  for (int j = 0; j < 8; ++j) EXPECT_NEAR(cw[j], analytic[j], 1e-14);
  const int n = 40000;
  std::vector<int> counts(8, 0);
  Rng sampler(2024);
  for (int i = 0; i < n; ++i) {
    const Pose s = density.sample_pose_given_descriptor(r, sampler);
    const int j = static_cast<int>(std::lround(s.position.x()));
    ASSERT_GE(j, 0);
    ASSERT_LT(j, 8);
    ASSERT_LT((s.position - kernels[j].pose.position).norm(), 10 * bw.position);
    ++counts[j];
  }
  EXPECT_LT(chi_square(counts, analytic, n), kChi2Critical7);
}

TEST(FeatureDensity, SamplesByWeightWithKernelSpreads) {
  Rng rng(22);
  const auto kernels = features_on_a_line(rng);
  const std::vector<double> w = {1, 2, 1, 3, 2, 1, 2, 0.5};
  const Bandwidth bw{0.005, 200, 1.5};
  const FeatureDensity density(kernels, w, bw);
  const int n = 40000;
  std::vector<int> counts(8, 0);
  Eigen::Vector3d sq = Eigen::Vector3d::Zero();
  Eigen::Vector2d sq_r = Eigen::Vector2d::Zero();
  double total_w = 0;
  for (double x : w) total_w += x;
  Rng sampler(3);
  for (int i = 0; i < n; ++i) {
    const Feature x = density.sample(sampler);
    const int j = static_cast<int>(std::lround(x.pose.position.x()));
    ASSERT_GE(j, 0);
    ASSERT_LT(j, 8);
    ++counts[j];
    sq += (x.pose.position - kernels[j].pose.position).cwiseAbs2();
    sq_r += (x.r - kernels[j].r).cwiseAbs2();
    ASSERT_NEAR(x.pose.rotation.norm(), 1.0, 1e-12);
  }
  std::vector<double> p(8);
  for (int j = 0; j < 8; ++j) p[j] = w[j] / total_w;
  EXPECT_LT(chi_square(counts, p, n), kChi2Critical7);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(sq[a] / n, bw.position * bw.position, 0.03 * bw.position * bw.position);
  for (int a = 0; a < 2; ++a) EXPECT_NEAR(sq_r[a] / n, bw.descriptor * bw.descriptor, 0.03 * bw.descriptor * bw.descriptor);
}

TEST(Sampling, ZeroWeightKernelsAreNeverPicked) {
  Rng rng(23);
  const auto kernels = features_on_a_line(rng);
  const std::vector<double> w = {0, 1, 0, 1, 0, 0, 0, 1};
  const FeatureDensity density(kernels, w, Bandwidth{});
  Rng sampler(4);
  for (int i = 0; i < 5000; ++i) {
    const int j = static_cast<int>(std::lround(density.sample(sampler).pose.position.x()));
    ASSERT_TRUE(j == 1 || j == 3 || j == 7) << j;
  }
  std::vector<double> raw = {0.0, 2.0, 0.0, 0.0};
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(sample_index(raw, sampler), 1u);
  // Unnormalised weights are normalised.
  const FeatureDensity scaled(kernels, std::vector<double>{0, 5, 0, 5, 0, 0, 0, 5}, Bandwidth{});
  for (int j = 0; j < 8; ++j) EXPECT_DOUBLE_EQ(scaled.weights()[j], density.weights()[j]);
}

TEST(Sampling, SameSeedSameSamples) {
  Rng rng(24);
  const auto kernels = random_features(50, rng);
  const FeatureDensity features(kernels, random_weights(50, rng), Bandwidth{});
  std::vector<Pose> poses;
  for (const auto& f : kernels) poses.push_back(f.pose);
  const PoseDensity pose_density(poses, random_weights(50, rng), 0.005, 200);
  std::vector<Eigen::VectorXd> centres(3, Eigen::VectorXd::Zero(4));
  centres[1].setOnes();
  const VectorDensity vectors(centres, {1, 1, 1}, 0.1);
  auto run = [&](std::uint64_t seed) {
    Rng a(seed);
    std::vector<double> out;
    for (int i = 0; i < 200; ++i) {
      const Feature x = features.sample(a);
      const Pose s = pose_density.sample(a);
      const Pose c = features.sample_pose_given_descriptor(Eigen::Vector2d(1, 2), a);
      const Eigen::VectorXd v = vectors.sample(a);
      for (const Pose& p : {x.pose, s, c}) {
        out.insert(out.end(), p.position.data(), p.position.data() + 3);
        out.insert(out.end(), p.rotation.coeffs().data(), p.rotation.coeffs().data() + 4);
      }
      out.push_back(x.r.x());
      out.insert(out.end(), v.data(), v.data() + v.size());
      out.push_back(static_cast<double>(sample_index(features.weights(), a)));
    }
    return out;
  };
  EXPECT_EQ(run(99), run(99));
  EXPECT_NE(run(99), run(100));
}

// ---------------------------------------------------------------------------------------
// Truncation: grid vs brute force, and the documented bound vs the exact density.

TEST(PoseDensity, GridMatchesBruteForceTruncation) {
  Rng rng(31);
  struct Case {
    const char* name;
    std::vector<Pose> kernels;
  };
  std::vector<Case> cases;
  cases.push_back({"sphere", sphere_poses(3000, 0.1, rng)});
  {
    std::vector<Pose> k;
    for (int i = 0; i < 300; ++i) k.push_back(Pose(Eigen::Vector3d(0.01, 0.02, 0.03), random_rotation(rng)));
    for (int i = 0; i < 300; ++i) k.push_back(Pose(uniform_box(rng, 0.0, 0.05), random_rotation(rng)));
    cases.push_back({"cluster", k});
  }
  {
    std::vector<Pose> k;  // a wide spread forces cells larger than the cut-off
    for (int i = 0; i < 200; ++i) k.push_back(Pose(uniform_box(rng, -0.03, 0.03), random_rotation(rng)));
    k.push_back(Pose(Eigen::Vector3d(-100, 50, 3), random_rotation(rng)));
    k.push_back(Pose(Eigen::Vector3d(100, -50, -300), random_rotation(rng)));
    cases.push_back({"wide", k});
  }
  {
    std::vector<Pose> k;  // flat: zero extent along z
    for (int i = 0; i < 500; ++i) k.push_back(Pose(Eigen::Vector3d(rng.uniform(0, 0.1), rng.uniform(0, 0.1), 0.0), random_rotation(rng)));
    cases.push_back({"plane", k});
  }
  cases.push_back({"single", {Pose(Eigen::Vector3d(1, 2, 3), random_rotation(rng))}});
  for (const Case& c : cases) {
    const auto w = random_weights(static_cast<int>(c.kernels.size()), rng);
    for (double cutoff : {0.0, 1.0, 3.0, 5.0}) {
      const PoseDensity density(c.kernels, w, 0.005, 50.0, Truncation{cutoff});
      for (int i = 0; i < 300; ++i) {
        Pose s;
        const Pose& near = c.kernels[rng.index(c.kernels.size())];
        switch (i % 3) {
          case 0:  // near a kernel
            s = Pose(near.position + 0.005 * rng.normal_vector<3>(), sample_theta(near.rotation, 50.0, rng));
            break;
          case 1:  // a few cut-offs away
            s = Pose(near.position + 0.02 * rng.normal_vector<3>(), random_rotation(rng));
            break;
          default:  // anywhere, including outside the kernels' bounding box
            s = Pose(near.position + uniform_box(rng, -0.2, 0.2), random_rotation(rng));
        }
        expect_same_log(density.log_pdf(s), brute_log_pdf(density, s, cutoff),
                        std::string(c.name) + " cutoff " + std::to_string(cutoff) + " query " + std::to_string(i));
      }
    }
  }
}

TEST(FeatureDensity, GridMatchesBruteForceTruncation) {
  Rng rng(32);
  const auto kernels = random_features(1500, rng, 0.08, 10.0);
  const auto w = random_weights(1500, rng);
  for (double cutoff : {0.0, 2.0, 5.0}) {
    const FeatureDensity density(kernels, w, Bandwidth{0.005, 30.0, 3.0}, Truncation{cutoff});
    for (int i = 0; i < 300; ++i) {
      const Feature& c = kernels[rng.index(kernels.size())];
      Feature x;
      x.pose = Pose(c.pose.position + 0.01 * rng.normal_vector<3>(), sample_theta(c.pose.rotation, 30.0, rng));
      x.r = c.r + 3.0 * rng.normal_vector<2>();
      expect_same_log(density.log_pdf(x), brute_log_pdf(density, x, cutoff), "cutoff " + std::to_string(cutoff));
    }
  }
}

TEST(PoseDensity, TruncationErrorWithinDocumentedBound) {
  Rng rng(33);
  const auto kernels = sphere_poses(4000, 0.05, rng);
  const auto w = random_weights(4000, rng);
  const double sigma = 0.005, kappa = 30.0;
  const PoseDensity exact(kernels, w, sigma, kappa, Truncation{0.0});
  EXPECT_EQ(exact.truncation_bound(), 0.0);
  for (double n : {1.0, 2.0, 3.0, 5.0}) {
    const PoseDensity truncated(kernels, w, sigma, kappa, Truncation{n});
    const double peak = std::pow(2 * kPi * sigma * sigma, -1.5) * std::exp(log_c4(kappa) + log_cosh(kappa));
    EXPECT_NEAR(truncated.truncation_bound(), std::exp(-0.5 * n * n) * peak, 1e-12 * peak);
    double worst_relative_to_bound = 0;
    for (int i = 0; i < 400; ++i) {
      const Pose& c = kernels[rng.index(kernels.size())];
      const Pose s(c.position + (i % 2 ? 0.004 : 0.012) * rng.normal_vector<3>(), sample_theta(c.rotation, kappa, rng));
      const double pe = std::exp(exact.log_pdf(s)), pt = std::exp(truncated.log_pdf(s));
      // The bound per query: e^{−n²/2} (2πσ²)^{−3/2} Σ_{skipped} w_j Θ(q | q_j).
      double skipped = 0;
      for (std::size_t j = 0; j < kernels.size(); ++j)
        if ((s.position - kernels[j].position).norm() > n * sigma)
          skipped += exact.weights()[j] * std::exp(log_theta(s.rotation, kernels[j].rotation, kappa));
      const double bound = std::exp(-0.5 * n * n) * std::pow(2 * kPi * sigma * sigma, -1.5) * skipped;
      EXPECT_LE(pt, pe * (1 + 1e-12));
      EXPECT_LE(pe - pt, bound * (1 + 1e-9) + 1e-12 * pe);
      EXPECT_LE(pe - pt, truncated.truncation_bound());
      if (bound > 0) worst_relative_to_bound = std::max(worst_relative_to_bound, (pe - pt) / bound);
    }
    EXPECT_GT(worst_relative_to_bound, 0.0) << "truncation must actually drop something at n = " << n;
  }
  // Beyond the cut-off from every kernel the truncated density is exactly zero.
  const PoseDensity truncated(kernels, w, sigma, kappa, Truncation{3.0});
  const Pose far(Eigen::Vector3d(0.5, 0.5, 0.5), Eigen::Quaterniond::Identity());
  EXPECT_EQ(truncated.log_pdf(far), -kInf);
  EXPECT_TRUE(std::isfinite(exact.log_pdf(far)));
}

TEST(PoseDensity, ExtremeConcentrationAndOddQueries) {
  Rng rng(34);
  const auto kernels = sphere_poses(100, 0.05, rng);
  for (double cutoff : {0.0, 5.0}) {
    const PoseDensity density(kernels, std::vector<double>(100, 1.0), 0.005, 1e6, Truncation{cutoff});
    const double at_kernel = density.log_pdf(kernels[7]);
    EXPECT_TRUE(std::isfinite(at_kernel));
    expect_same_log(at_kernel, brute_log_pdf(density, kernels[7], cutoff), "kappa 1e6", 1e6);
    // An orientation 90° away: every Θ term is e^{−~3e5} of its peak, still no underflow to −∞.
    Pose turned = kernels[7];
    turned.rotation = kernels[7].rotation * Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()));
    EXPECT_TRUE(std::isfinite(density.log_pdf(turned)));
    expect_same_log(density.log_pdf(turned), brute_log_pdf(density, turned, cutoff), "kappa 1e6, turned", 1e6);
    // Θ(q) = Θ(−q) for the whole set.
    Pose flipped = kernels[7];
    flipped.rotation.coeffs() = -flipped.rotation.coeffs();
    EXPECT_EQ(density.log_pdf(flipped), at_kernel);
    Pose bad = kernels[7];
    bad.position.x() = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(std::isnan(density.log_pdf(bad)));
    bad = kernels[7];
    bad.rotation.w() = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(std::isnan(density.log_pdf(bad)));
    bad = kernels[7];
    bad.position.y() = kInf;
    EXPECT_EQ(density.log_pdf(bad), -kInf);
  }
}

TEST(PoseDensity, CopiesAndMovesEvaluateAlike) {
  Rng rng(35);
  const auto kernels = sphere_poses(500, 0.05, rng);
  PoseDensity original(kernels, random_weights(500, rng), 0.005, 200.0);
  const Pose s(kernels[3].position + Eigen::Vector3d(0.002, 0, 0), kernels[3].rotation);
  const double v = original.log_pdf(s);
  PoseDensity copy = original;
  EXPECT_EQ(copy.log_pdf(s), v);
  PoseDensity moved = std::move(copy);
  EXPECT_EQ(moved.log_pdf(s), v);
  PoseDensity other(kernels, std::vector<double>(500, 1.0), 0.01, 5.0, Truncation{0.0});
  other = moved;
  EXPECT_EQ(other.log_pdf(s), v);
  FeatureDensity f(random_features(20, rng), Bandwidth{});
  const Feature x = f.kernels()[0];
  FeatureDensity g = f;
  EXPECT_EQ(g.log_pdf(x), f.log_pdf(x));
}

// ---------------------------------------------------------------------------------------
// The vector code: its exponential, and its two builds (baseline, AVX2).

TEST(VectorCode, ExponentialIsAccurateToRounding) {
  double worst = 0;
  for (int i = 0; i <= 200000; ++i) {
    const double x = -700.0 * i / 200000.0;
    worst = std::max(worst, std::abs(detail::vector_exp(x) / std::exp(x) - 1.0));
  }
  for (double x : {-1e-300, -1e-12, -0.5 * std::log(2.0), -std::log(2.0), -1.0, -60.0}) {
    worst = std::max(worst, std::abs(detail::vector_exp(x) / std::exp(x) - 1.0));
  }
  EXPECT_LT(worst, 5e-16);
  EXPECT_EQ(detail::vector_exp(0.0), 1.0);
  EXPECT_EQ(detail::vector_exp(-700.5), 0.0);
  EXPECT_EQ(detail::vector_exp(-kInf), 0.0);
}

TEST(VectorCode, BaselineAndAvx2BuildsAgreeBitwise) {
  Rng rng(36);
  const auto features = random_features(3000, rng, 0.1, 10.0);
  std::vector<Pose> poses;
  for (const auto& f : features) poses.push_back(f.pose);
  const auto w = random_weights(3000, rng);
  for (double cutoff : {0.0, 3.0, 5.0}) {
    const PoseDensity pose_density(poses, w, 0.005, 200.0, Truncation{cutoff});
    const FeatureDensity feature_density(features, w, Bandwidth{0.005, 200.0, 3.0}, Truncation{cutoff});
    for (int i = 0; i < 200; ++i) {
      const Feature& c = features[rng.index(features.size())];
      Feature x;
      x.pose = Pose(c.pose.position + 0.006 * rng.normal_vector<3>(), sample_theta(c.pose.rotation, 200.0, rng));
      x.r = c.r + 3.0 * rng.normal_vector<2>();
      const double best_pose = pose_density.log_pdf(x.pose), best_feature = feature_density.log_pdf(x);
      {
        const detail::ScopedBaselineVectorCode baseline;
        EXPECT_STREQ(detail::vector_code_in_use(), "baseline");
        EXPECT_EQ(pose_density.log_pdf(x.pose), best_pose);
        EXPECT_EQ(feature_density.log_pdf(x), best_feature);
      }
      expect_same_log(best_pose, brute_log_pdf(pose_density, x.pose, cutoff), "pose", 200.0);
    }
  }
  std::printf("vector code in use: %s\n", detail::vector_code_in_use());
}

TEST(VectorCode, FastSumEqualsTheReferenceSum) {
  // The kernel sum (kde_eval.hpp) against the previous evaluation and brute force: at kernels,
  // between them, far away, on the cut-off sphere, with kernels turned away, and exact over
  // more kernels than one buffer holds (the running rescale).
  Rng rng(37);
  const auto features = random_features(6000, rng, 0.06, 10.0);
  std::vector<Pose> poses;
  for (const auto& f : features) poses.push_back(f.pose);
  const auto w = random_weights(6000, rng);
  double worst = 0.0;
  int on_sphere = 0;
  for (double cutoff : {0.0, 3.0, 5.0}) {
    const PoseDensity pose_density(poses, w, 0.005, 200.0, Truncation{cutoff});
    const FeatureDensity feature_density(features, w, Bandwidth{0.005, 200.0, 3.0}, Truncation{cutoff});
    for (int i = 0; i < 300; ++i) {
      const Feature& c = features[rng.index(features.size())];
      Feature x;
      const int kind = i % 5;
      if (kind == 0) {
        x.pose = c.pose;  // at a kernel
      } else if (kind == 1) {
        x.pose = Pose(c.pose.position + 0.006 * rng.normal_vector<3>(), sample_theta(c.pose.rotation, 200.0, rng));
      } else if (kind == 2) {  // far from every kernel
        x.pose = Pose(c.pose.position + Eigen::Vector3d(0.5, 0.0, 0.0), c.pose.rotation);
      } else if (kind == 3) {  // exactly on a kernel's cut-off sphere (where truncated)
        const double r = (cutoff > 0 ? cutoff : 5.0) * 0.005;
        x.pose = Pose(c.pose.position + r * rng.unit_vector(), c.pose.rotation);
        ++on_sphere;
      } else {  // turned a quarter turn away
        x.pose = Pose(c.pose.position, c.pose.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, rng.unit_vector())));
      }
      x.r = c.r + 3.0 * rng.normal_vector<2>();
      const double fast_pose = pose_density.log_pdf(x.pose), fast_feature = feature_density.log_pdf(x);
      double reference_pose, reference_feature;
      {
        const detail::ScopedReferenceKernelSum reference;
        reference_pose = pose_density.log_pdf(x.pose);
        reference_feature = feature_density.log_pdf(x);
      }
      const std::string what = "cutoff " + std::to_string(cutoff) + ", query kind " + std::to_string(kind);
      if (reference_pose == -kInf) {
        EXPECT_EQ(fast_pose, -kInf) << what;
      } else {
        EXPECT_NEAR(fast_pose, reference_pose, 1e-12 * std::max(1.0, std::abs(reference_pose))) << what;
        worst = std::max(worst, std::abs(fast_pose - reference_pose));
      }
      if (reference_feature == -kInf) {
        EXPECT_EQ(fast_feature, -kInf) << what;
      } else {
        EXPECT_NEAR(fast_feature, reference_feature, 1e-12 * std::max(1.0, std::abs(reference_feature))) << what;
      }
      expect_same_log(fast_pose, brute_log_pdf(pose_density, x.pose, cutoff), "brute force, " + what, 200.0);
      expect_same_log(fast_feature, brute_log_pdf(feature_density, x, cutoff), "brute force (feature), " + what, 200.0);
    }
  }
  EXPECT_GT(on_sphere, 0);
  // 3 000 equal kernels at one pose: every term is kept, so the buffer fills and is summed
  // three times; the sum is 3 000 equal terms (log Q = the single kernel's log pdf).
  const Pose centre(Eigen::Vector3d(0.01, 0.02, 0.03), random_rotation(rng));
  for (double cutoff : {0.0, 5.0}) {
    const PoseDensity same(std::vector<Pose>(3000, centre), std::vector<double>(3000, 1.0), 0.005, 200.0, Truncation{cutoff});
    const PoseDensity single({centre}, {1.0}, 0.005, 200.0, Truncation{cutoff});
    const Pose x(centre.position + Eigen::Vector3d(0.003, 0.0, 0.0), centre.rotation);
    EXPECT_NEAR(same.log_pdf(x), single.log_pdf(x), 1e-12 * std::abs(single.log_pdf(x)));
    const detail::ScopedReferenceKernelSum reference;
    EXPECT_NEAR(same.log_pdf(x), single.log_pdf(x), 1e-12 * std::abs(single.log_pdf(x)));
  }
  std::printf("largest |fast - reference| in log: %.3g\n", worst);
}

TEST(PoseDensity, LogPdfEachEqualsOneByOne) {
  Rng rng(39);
  std::vector<PoseDensity> densities;
  for (int d = 0; d < 5; ++d) {
    const auto features = random_features(800, rng, 0.05, 10.0);
    std::vector<Pose> poses;
    for (const auto& f : features) poses.push_back(f.pose);
    densities.emplace_back(poses, random_weights(800, rng), 0.005, 200.0, Truncation{d == 4 ? 0.0 : 5.0});
  }
  std::vector<Pose> queries;
  for (int i = 0; i < 5; ++i)
    queries.push_back(Pose(densities[static_cast<std::size_t>(i)].kernels()[7].position + 0.003 * rng.normal_vector<3>(),
                           random_rotation(rng)));
  queries[2].position.x() = std::numeric_limits<double>::quiet_NaN();
  queries[3].position += Eigen::Vector3d(1.0, 0.0, 0.0);  // beyond every kernel's cut-off
  std::vector<const PoseDensity*> pointers;
  std::vector<const Pose*> poses;
  for (int i = 0; i < 5; ++i) {
    pointers.push_back(&densities[static_cast<std::size_t>(i)]);
    poses.push_back(&queries[static_cast<std::size_t>(i)]);
  }
  std::vector<double> out(5);
  PoseDensity::log_pdf_each(pointers.data(), poses.data(), 5, out.data());
  for (int i = 0; i < 5; ++i) {
    const double one = densities[static_cast<std::size_t>(i)].log_pdf(queries[static_cast<std::size_t>(i)]);
    if (std::isnan(one)) {
      EXPECT_TRUE(std::isnan(out[static_cast<std::size_t>(i)]));
    } else {
      EXPECT_EQ(out[static_cast<std::size_t>(i)], one) << i;
    }
  }
  EXPECT_EQ(out[3], -kInf);
  std::vector<Eigen::Matrix<double, 7, 1>> gradients(5);
  PoseDensity::log_pdf_and_gradient_each(pointers.data(), poses.data(), 5, out.data(), gradients.data());
  for (int i = 0; i < 5; ++i) {
    Eigen::Matrix<double, 7, 1> g;
    const Pose& q = queries[static_cast<std::size_t>(i)];
    const double one = densities[static_cast<std::size_t>(i)].log_pdf_and_gradient(q.position, q.rotation, g);
    if (std::isnan(one)) {
      EXPECT_TRUE(std::isnan(out[static_cast<std::size_t>(i)]));
    } else {
      EXPECT_EQ(out[static_cast<std::size_t>(i)], one) << i;
    }
    EXPECT_EQ(gradients[static_cast<std::size_t>(i)], g) << i;
  }
}

TEST(VectorCode, DescriptorTermsMatchAScalarLoop) {
  // descriptor_terms against the scalar loop it stands for (std::exp), and bitwise between
  // the builds: over one to three ranges of whole blocks of 4 (kernels padded with −∞
  // weights), each term e^{a − m} or 0 below the drop, each block's running lane sums.
  Rng rng(38);
  for (int trial = 0; trial < 40; ++trial) {
    const std::size_t n = 4 * (1 + static_cast<std::size_t>(rng.uniform() * 60));
    std::vector<double> log_w(n), r0(n), r1(n);
    for (std::size_t k = 0; k < n; ++k) {
      log_w[k] = k % 5 == 4 ? -kInf : std::log(rng.uniform(1e-6, 1.0));
      r0[k] = rng.uniform(-80, 80);
      r1[k] = rng.uniform(-80, 80);
    }
    std::vector<std::uint32_t> ranges;  // ascending, disjoint, multiples of 4
    std::uint32_t at = 0;
    const int count = 1 + trial % 3;
    for (int c = 0; c < count && at < n; ++c) {
      const std::uint32_t begin = at + 4 * static_cast<std::uint32_t>(rng.uniform() * 3);
      const std::uint32_t end = std::min<std::uint32_t>(static_cast<std::uint32_t>(n), begin + 4 * (1 + static_cast<std::uint32_t>(rng.uniform() * 20)));
      if (begin >= end) break;
      ranges.push_back(begin);
      ranges.push_back(end);
      at = end;
    }
    if (ranges.empty()) continue;
    const std::size_t range_count = ranges.size() / 2;
    std::vector<std::uint32_t> order;  // the kernels in the order the ranges list them
    for (std::size_t c = 0; c < range_count; ++c)
      for (std::uint32_t k = ranges[2 * c]; k < ranges[2 * c + 1]; ++k) order.push_back(k);
    const double x = rng.uniform(-100, 100), y = rng.uniform(-100, 100), inv = 0.5 / (4.0 * 4.0), drop = 40.0;
    std::vector<double> terms(order.size()), blocks(order.size()), terms_b(order.size()), blocks_b(order.size());
    double m = 0.0, m_base = 0.0;
    const double total = detail::descriptor_terms(log_w.data(), r0.data(), r1.data(), ranges.data(), range_count, x, y,
                                                  inv, drop, terms.data(), blocks.data(), &m);
    std::vector<double> t(order.size());
    double expect_m = -kInf;
    for (std::size_t i = 0; i < order.size(); ++i) {
      const std::uint32_t k = order[i];
      t[i] = log_w[k] - ((x - r0[k]) * (x - r0[k]) + (y - r1[k]) * (y - r1[k])) * inv;
      expect_m = std::max(expect_m, t[i]);
    }
    EXPECT_EQ(m, expect_m);
    double lane[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < order.size(); ++i) {
      const double e = t[i] > expect_m - drop ? std::exp(t[i] - expect_m) : 0.0;
      EXPECT_NEAR(terms[i], e, 1e-14 * e) << i;
      lane[i % 4] += e;
      if (i % 4 == 3) {
        for (int l = 0; l < 4; ++l) EXPECT_NEAR(blocks[i - 3 + l], lane[l], 1e-14 * lane[l]) << i;
      }
    }
    const double expect_total = (lane[0] + lane[1]) + (lane[2] + lane[3]);
    if (expect_m == -kInf) {
      EXPECT_EQ(total, 0.0);
    } else {
      EXPECT_NEAR(total, expect_total, 1e-14 * expect_total);
      EXPECT_GE(total, 1.0);  // the largest term is e^0
    }
    const detail::ScopedBaselineVectorCode baseline;
    EXPECT_EQ(detail::descriptor_terms(log_w.data(), r0.data(), r1.data(), ranges.data(), range_count, x, y, inv, drop,
                                       terms_b.data(), blocks_b.data(), &m_base),
              total);
    EXPECT_EQ(terms_b, terms);
    EXPECT_EQ(blocks_b, blocks);
    EXPECT_EQ(m_base, m);
  }
}

// ---------------------------------------------------------------------------------------
// Bad input.

TEST(Densities, BadInputThrows) {
  Rng rng(41);
  const auto features = random_features(3, rng);
  std::vector<Pose> poses;
  for (const auto& f : features) poses.push_back(f.pose);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  using W = std::vector<double>;
  // Weights.
  for (const W& w : {W{1, nan, 1}, W{1, -1, 1}, W{1, kInf, 1}, W{0, 0, 0}, W{1, 1}, W{1, 1, 1, 1}}) {
    EXPECT_THROW(PoseDensity(poses, w, 0.005, 200), std::invalid_argument);
    EXPECT_THROW(FeatureDensity(features, w, Bandwidth{}), std::invalid_argument);
  }
  // Empty sets.
  EXPECT_THROW(PoseDensity({}, {}, 0.005, 200), std::invalid_argument);
  EXPECT_THROW(FeatureDensity(std::vector<Feature>{}, Bandwidth{}), std::invalid_argument);
  EXPECT_THROW(VectorDensity({}, {}, 0.1), std::invalid_argument);
  // Bandwidths and κ.
  for (double bad : {0.0, -0.1, nan, kInf}) {
    EXPECT_THROW(PoseDensity(poses, W{1, 1, 1}, bad, 200), std::invalid_argument);
    EXPECT_THROW(PoseDensity(poses, W{1, 1, 1}, 0.005, bad), std::invalid_argument);
    EXPECT_THROW(FeatureDensity(features, Bandwidth{bad, 200, 5}), std::invalid_argument);
    EXPECT_THROW(FeatureDensity(features, Bandwidth{0.005, bad, 5}), std::invalid_argument);
    EXPECT_THROW(FeatureDensity(features, Bandwidth{0.005, 200, bad}), std::invalid_argument);
    EXPECT_THROW(VectorDensity({Eigen::VectorXd::Zero(2)}, {1}, bad), std::invalid_argument);
  }
  for (double bad : {-1.0, nan, kInf}) EXPECT_THROW(PoseDensity(poses, W{1, 1, 1}, 0.005, 200, Truncation{bad}), std::invalid_argument);
  // Kernel centres.
  auto bad_poses = poses;
  bad_poses[1].position.x() = nan;
  EXPECT_THROW(PoseDensity(bad_poses, W{1, 1, 1}, 0.005, 200), std::invalid_argument);
  bad_poses = poses;
  bad_poses[2].rotation.coeffs() *= 2.0;
  EXPECT_THROW(PoseDensity(bad_poses, W{1, 1, 1}, 0.005, 200), std::invalid_argument);
  auto bad_features = features;
  bad_features[0].r.x() = nan;
  EXPECT_THROW(FeatureDensity(bad_features, Bandwidth{}), std::invalid_argument);
  // Vector density shapes.
  EXPECT_THROW(VectorDensity({Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(3)}, {1, 1}, 0.1), std::invalid_argument);
  EXPECT_THROW(VectorDensity({Eigen::VectorXd::Zero(0)}, {1}, 0.1), std::invalid_argument);
  const VectorDensity v({Eigen::VectorXd::Zero(2)}, {1}, 0.1);
  EXPECT_THROW(v.log_pdf(Eigen::VectorXd::Zero(3)), std::invalid_argument);
  // Conditionals need a finite descriptor.
  const FeatureDensity f(features, Bandwidth{});
  EXPECT_THROW(f.conditional_weights(Eigen::Vector2d(nan, 0)), std::invalid_argument);
  EXPECT_THROW(f.sample_pose_given_descriptor(Eigen::Vector2d(0, kInf), rng), std::invalid_argument);
  // sample_index.
  for (const W& w : {W{}, W{0, 0}, W{1, -1}, W{1, nan}}) EXPECT_THROW(sample_index(w, rng), std::invalid_argument);
}

TEST(Densities, SlightlyDriftedQuaternionsAreRenormalised) {
  Rng rng(42);
  std::vector<Pose> poses = {Pose(Eigen::Vector3d::Zero(), random_rotation(rng))};
  const Pose reference = poses[0];
  poses[0].rotation.coeffs() *= 1.0 + 1e-9;
  const PoseDensity density(poses, {1.0}, 0.005, 200);
  EXPECT_NEAR(density.kernels()[0].rotation.norm(), 1.0, 1e-15);
  EXPECT_NEAR(density.log_pdf(reference), brute_log_pdf(density, reference, 0.0), 1e-12);
}

}  // namespace
}  // namespace basin::density

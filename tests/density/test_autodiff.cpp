// The templated evaluation paths against the double path and against central finite
// differences. Ceres is linked here only, for ceres::Jet; the density module never includes it.
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <cmath>
#include <vector>

#include "basin/density/kde.hpp"
#include "basin/density/kernels.hpp"
#include "basin/density/scalar.hpp"

namespace basin::density {
namespace {

using Jet7 = ceres::Jet<double, 7>;

/// A hand-written dual number: anything with a value member `a` is a scalar to scalar_value.
struct Dual {
  double a;
  double v;
};
struct DualOfDual {
  Dual a;
};

TEST(ScalarValue, DoubleJetsAndHandWrittenDuals) {
  EXPECT_EQ(scalar_value(2.5), 2.5);
  EXPECT_EQ(scalar_value(2.5f), 2.5);
  EXPECT_EQ(scalar_value(Dual{1.5, 7.0}), 1.5);
  EXPECT_EQ(scalar_value(DualOfDual{Dual{-3.0, 1.0}}), -3.0);
  Jet7 j(0.75, 2);
  EXPECT_EQ(scalar_value(j), 0.75);
  ceres::Jet<Jet7, 2> nested(Jet7(0.25, 1), 0);
  EXPECT_EQ(scalar_value(nested), 0.25);
}

Eigen::Quaterniond random_rotation(Rng& rng) {
  return Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized();
}

PoseDensity make_density(double cutoff, Rng& rng) {
  std::vector<Pose> kernels;
  std::vector<double> w;
  const Eigen::Quaterniond base = random_rotation(rng);
  for (int j = 0; j < 400; ++j) {
    // Clustered orientations, so that many kernels shape the gradient.
    kernels.push_back(Pose(Eigen::Vector3d(rng.uniform(0, 0.03), rng.uniform(0, 0.03), rng.uniform(0, 0.03)),
                           sample_theta(base, 20.0, rng)));
    w.push_back(rng.uniform(0.1, 1.0));
  }
  return PoseDensity(kernels, w, 0.005, 200.0, Truncation{cutoff});
}

/// log Q as a function of x = (p, q.x, q.y, q.z, q.w) ∈ R^7 (q not renormalised).
double value_at(const PoseDensity& d, const Eigen::Matrix<double, 7, 1>& x) {
  const Eigen::Vector3d p = x.head<3>();
  const Eigen::Quaterniond q(x[6], x[3], x[4], x[5]);
  return d.log_pdf(p, q);
}

TEST(PoseDensityAutodiff, TemplatedDoubleMatchesPosePath) {
  Rng rng(51);
  for (double cutoff : {0.0, 3.0}) {
    const PoseDensity d = make_density(cutoff, rng);
    for (int i = 0; i < 50; ++i) {
      const Pose& c = d.kernels()[rng.index(d.size())];
      const Pose s(c.position + 0.004 * rng.normal_vector<3>(), sample_theta(c.rotation, 200.0, rng));
      EXPECT_EQ(d.log_pdf<double>(s.position, s.rotation), d.log_pdf(s));
    }
  }
}

TEST(PoseDensityAutodiff, JetGradientMatchesCentralDifferences) {
  Rng rng(52);
  for (double cutoff : {0.0, 5.0}) {
    const PoseDensity d = make_density(cutoff, rng);
    int checked = 0;
    for (int i = 0; i < 40; ++i) {
      const Pose& c = d.kernels()[rng.index(d.size())];
      const Pose s(c.position + 0.004 * rng.normal_vector<3>(), sample_theta(c.rotation, 200.0, rng));
      Eigen::Matrix<double, 7, 1> x;
      x << s.position, s.rotation.x(), s.rotation.y(), s.rotation.z(), s.rotation.w();
      // Jets seeded with the 7 coordinates.
      Eigen::Matrix<Jet7, 3, 1> pj;
      for (int a = 0; a < 3; ++a) pj[a] = Jet7(x[a], a);
      const Eigen::Quaternion<Jet7> qj(Jet7(x[6], 6), Jet7(x[3], 3), Jet7(x[4], 4), Jet7(x[5], 5));
      const Jet7 result = d.log_pdf(pj, qj);
      const double v = d.log_pdf(s);
      EXPECT_NEAR(result.a, v, 1e-12 * std::max(1.0, std::abs(v)));
      // Central differences; steps well inside the cut-off's discontinuity scale.
      for (int k = 0; k < 7; ++k) {
        const double h = 1e-7;
        Eigen::Matrix<double, 7, 1> xp = x, xm = x;
        xp[k] += h;
        xm[k] -= h;
        const double fd = (value_at(d, xp) - value_at(d, xm)) / (2 * h);
        const double scale = std::max({1.0, std::abs(fd), std::abs(result.v[k])});
        EXPECT_NEAR(result.v[k], fd, 2e-5 * scale) << "cutoff " << cutoff << " query " << i << " coordinate " << k;
      }
      ++checked;
    }
    EXPECT_EQ(checked, 40);
  }
}

TEST(PoseDensityAutodiff, FarQueriesGiveMinusInfinityOrFiniteLikeTheDoublePath) {
  Rng rng(53);
  const PoseDensity truncated = make_density(3.0, rng);
  Eigen::Matrix<Jet7, 3, 1> far;
  for (int a = 0; a < 3; ++a) far[a] = Jet7(1.0, a);
  const Eigen::Quaternion<Jet7> q(Jet7(1.0, 6), Jet7(0.0, 3), Jet7(0.0, 4), Jet7(0.0, 5));
  EXPECT_EQ(truncated.log_pdf(far, q).a, -std::numeric_limits<double>::infinity());
  const PoseDensity exact = make_density(0.0, rng);
  const Jet7 v = exact.log_pdf(far, q);
  EXPECT_TRUE(std::isfinite(v.a));
  EXPECT_TRUE(v.v.allFinite());
  EXPECT_NEAR(v.a, exact.log_pdf(Pose(Eigen::Vector3d::Ones(), Eigen::Quaterniond::Identity())), 1e-9 * std::abs(v.a));
}

TEST(VectorDensityAutodiff, JetGradientMatchesCentralDifferences) {
  Rng rng(54);
  std::vector<Eigen::VectorXd> centres;
  for (int j = 0; j < 6; ++j) centres.push_back(Eigen::VectorXd::Random(5));
  const VectorDensity d(centres, {1, 2, 3, 1, 2, 3}, 0.4);
  using Jet5 = ceres::Jet<double, 5>;
  for (int i = 0; i < 20; ++i) {
    const Eigen::VectorXd x = centres[i % 6] + 0.3 * Eigen::VectorXd::Random(5);
    Eigen::Matrix<Jet5, Eigen::Dynamic, 1> xj(5);
    for (int k = 0; k < 5; ++k) xj[k] = Jet5(x[k], k);
    const Jet5 r = d.log_pdf(xj);
    EXPECT_NEAR(r.a, d.log_pdf(x), 1e-13 * std::max(1.0, std::abs(r.a)));
    // Fixed-size vectors of double go through the template too.
    const Eigen::Matrix<double, 5, 1> fixed = x;
    EXPECT_NEAR(d.log_pdf(fixed), d.log_pdf(x), 1e-15 * std::max(1.0, std::abs(r.a)));
    for (int k = 0; k < 5; ++k) {
      const double h = 1e-6;
      Eigen::VectorXd xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      const double fd = (d.log_pdf(xp) - d.log_pdf(xm)) / (2 * h);
      EXPECT_NEAR(r.v[k], fd, 1e-6 * std::max(1.0, std::abs(fd)));
    }
  }
}

}  // namespace
}  // namespace basin::density

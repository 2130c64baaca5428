#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "basin/core/rng.hpp"

namespace basin {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.normal(), y = b.normal(), z = c.normal();
    EXPECT_EQ(x, y);
    differs |= (x != z);
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, SplitIsAPureFunctionOfSeedAndStream) {
  Rng parent(7);
  Rng child_before = parent.split(3);
  for (int i = 0; i < 10; ++i) parent.uniform();
  Rng child_after = parent.split(3);
  Rng other = parent.split(4);
  EXPECT_EQ(child_before.bits(), child_after.bits());
  EXPECT_NE(parent.split(3).bits(), other.bits());
}

TEST(Rng, UniformAndNormalMoments) {
  Rng rng(11);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, sn4 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    su2 += u * u;
    const double z = rng.normal();
    sn += z;
    sn2 += z * z;
    sn4 += z * z * z * z;
  }
  // Standard errors: uniform mean 1/sqrt(12 n) ≈ 6.5e-4; normal mean 1/sqrt(n) ≈ 2.2e-3.
  EXPECT_NEAR(su / n, 0.5, 4e-3);
  EXPECT_NEAR(su2 / n, 1.0 / 3.0, 4e-3);
  EXPECT_NEAR(sn / n, 0.0, 1.2e-2);
  EXPECT_NEAR(sn2 / n, 1.0, 1.5e-2);
  EXPECT_NEAR(sn4 / n, 3.0, 0.1);
}

TEST(Rng, IndexIsUniform) {
  Rng rng(5);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) ++counts[rng.index(7)];
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / 7.0) * (c - n / 7.0) / (n / 7.0);
  EXPECT_LT(chi2, 22.46);  // chi-square, 6 dof, p = 0.001
}

}  // namespace
}  // namespace basin

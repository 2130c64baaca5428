#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "basin/core/log_math.hpp"

namespace basin {
namespace {

TEST(LogMath, LogSumExpMatchesDirectSumWhereRepresentable) {
  const std::vector<double> x = {-1.0, 0.5, 2.0, -3.0};
  double direct = 0;
  for (double v : x) direct += std::exp(v);
  EXPECT_NEAR(log_sum_exp(x), std::log(direct), 1e-14);
  LogSumExp acc;
  for (double v : x) acc.add(v);
  EXPECT_NEAR(acc.value(), std::log(direct), 1e-14);
  EXPECT_NEAR(log_add_exp(x[0], x[1]), std::log(std::exp(x[0]) + std::exp(x[1])), 1e-14);
}

TEST(LogMath, NoOverflowOrUnderflow) {
  // exp(1000) overflows and exp(-1000) underflows; the log-domain sums do not.
  EXPECT_NEAR(log_sum_exp(std::vector<double>{1000.0, 1000.0}), 1000.0 + std::log(2.0), 1e-12);
  EXPECT_NEAR(log_sum_exp(std::vector<double>{-1000.0, -1000.0}), -1000.0 + std::log(2.0), 1e-12);
  LogSumExp acc;
  acc.add(-1000.0);
  acc.add(1000.0);  // a larger term after a smaller one rescales the running sum
  EXPECT_NEAR(acc.value(), 1000.0, 1e-12);
}

TEST(LogMath, EmptyAndMinusInfinity) {
  EXPECT_EQ(log_sum_exp(std::vector<double>{}), kLogZero);
  EXPECT_EQ(log_sum_exp(std::vector<double>{kLogZero, kLogZero}), kLogZero);
  EXPECT_EQ(log_add_exp(kLogZero, 1.5), 1.5);
  LogSumExp acc;
  EXPECT_EQ(acc.value(), kLogZero);
}

}  // namespace
}  // namespace basin

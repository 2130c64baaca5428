// The success rates and their Wilson intervals.
#include <gtest/gtest.h>

#include <vector>

#include "basin/eval/statistics.hpp"

namespace basin::eval {
namespace {

TEST(Wilson, MatchesTheClosedFormAndKnownValues) {
  // Known value: 12/15 at 95 % → [0.548, 0.930] (Wilson score interval).
  const Rate r = wilson(12, 15);
  EXPECT_NEAR(r.rate, 0.8, 1e-12);
  EXPECT_NEAR(r.low, 0.5481, 1e-3);
  EXPECT_NEAR(r.high, 0.9295, 1e-3);
  // Closed form at p = 0: [0, z²/(n + z²)].
  const double z = 1.959963984540054;
  const Rate zero = wilson(0, 15);
  EXPECT_DOUBLE_EQ(zero.low, 0.0);
  EXPECT_NEAR(zero.high, z * z / (15 + z * z), 1e-12);
  const Rate all = wilson(15, 15);
  EXPECT_NEAR(all.low, 15 / (15 + z * z), 1e-12);
  EXPECT_DOUBLE_EQ(all.high, 1.0);
  EXPECT_EQ(wilson(0, 0).trials, 0);
}

// Each rate counts its own outcome: four records with lift/strict/held set independently.
TEST(Wilson, EachRateCountsItsOwnOutcome) {
  std::vector<TrialRecord> rs(4);
  rs[0].success_lift = rs[0].success_strict = rs[0].held = true;
  rs[1].success_lift = rs[1].held = true;
  rs[2].held = true;
  const Rate lift = lift_rate(rs), strict = strict_rate(rs), held = held_rate(rs);
  EXPECT_EQ(lift.successes, 2);
  EXPECT_EQ(strict.successes, 1);
  EXPECT_EQ(held.successes, 3);
  EXPECT_EQ(held.trials, 4);
  EXPECT_DOUBLE_EQ(held.low, wilson(3, 4).low);
}

}  // namespace
}  // namespace basin::eval

#include "basin/eval/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace basin::eval {

Rate wilson(int successes, int trials, double z) {
  Rate r;
  r.successes = successes;
  r.trials = trials;
  if (trials <= 0) return r;
  const double n = trials, p = successes / n, z2 = z * z;
  r.rate = p;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  r.low = std::max(0.0, centre - half);
  r.high = std::min(1.0, centre + half);
  return r;
}

namespace {
Rate rate_of(const std::vector<TrialRecord>& records, bool TrialRecord::*outcome) {
  int s = 0;
  for (const TrialRecord& r : records) s += r.*outcome ? 1 : 0;
  return wilson(s, static_cast<int>(records.size()));
}
}  // namespace

Rate lift_rate(const std::vector<TrialRecord>& records) { return rate_of(records, &TrialRecord::success_lift); }
Rate strict_rate(const std::vector<TrialRecord>& records) { return rate_of(records, &TrialRecord::success_strict); }
Rate judged_lift_rate(const std::vector<TrialRecord>& records) { return rate_of(records, &TrialRecord::judged_lift); }
Rate judged_strict_rate(const std::vector<TrialRecord>& records) {
  return rate_of(records, &TrialRecord::judged_strict);
}
Rate held_rate(const std::vector<TrialRecord>& records) { return rate_of(records, &TrialRecord::held); }

}  // namespace basin::eval

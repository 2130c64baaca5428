// basin/eval/statistics.hpp — success rates of the experiment's trials with their 95 %
// Wilson score intervals.
#pragma once

#include <vector>

#include "basin/eval/records.hpp"

namespace basin::eval {

/// Successes over trials with the 95 % Wilson score interval.
struct Rate {
  int successes = 0;
  int trials = 0;
  double rate = 0.0, low = 0.0, high = 0.0;
};
Rate wilson(int successes, int trials, double z = 1.959963984540054);
Rate lift_rate(const std::vector<TrialRecord>& records);
Rate strict_rate(const std::vector<TrialRecord>& records);
/// The randomised judge's lift and strict rates (TrialRecord::judged_*), over every record: a
/// record the judge did not run counts as a failure, as a trial without a plan does.
Rate judged_lift_rate(const std::vector<TrialRecord>& records);
Rate judged_strict_rate(const std::vector<TrialRecord>& records);
/// The `held` diagnostic's rate (not a verdict of the protocol).
Rate held_rate(const std::vector<TrialRecord>& records);

}  // namespace basin::eval

#include "basin/choice/proxy_choice.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace basin::choice {

void ProxyCheck::validate(const std::string& name) const {
  auto bad = [&](const char* field, const char* rule, const std::string& value) {
    throw std::invalid_argument(name + "." + field + " must be " + rule + ", got " + value);
  };
  if (errors < 0) bad("errors", ">= 0", std::to_string(errors));
  if (!(error_m >= 0) || !std::isfinite(error_m)) bad("error_m", "finite and >= 0", std::to_string(error_m));
  if (!(error_rad >= 0) || !std::isfinite(error_rad)) bad("error_rad", "finite and >= 0", std::to_string(error_rad));
}

ProxyChoice choose_by_trials(std::size_t k, int per_grasp, const std::function<bool(std::size_t, int)>& run) {
  ProxyChoice choice;
  for (std::size_t i = 0; i < k && choice.score < per_grasp; ++i) {
    int score = 0;
    bool out = false;  // this grasp can no longer be chosen: its last trials are skipped
    for (int j = 0; j < per_grasp && !out; ++j) {
      if (run(i, j)) ++score;
      ++choice.tried;
      const int most = score + per_grasp - 1 - j;  // its score if every trial left lifts
      // Ties go to the better rank (the best so far).
      out = j + 1 < per_grasp && choice.score > 0 && most <= choice.score;
    }
    if (out) continue;
    if (score > choice.score) {
      choice.index = i;
      choice.score = score;
    }
  }
  return choice;
}

sim::TrialOptions lift_test(sim::TrialOptions trial) {
  trial.disturbances = false;
  trial.record_interval = 0.0;
  return trial;
}

ProxyChoice choose_on_proxy(const hand::HandModel& hand, const objects::Object& proxy, const std::vector<formats::Grasp>& grasps,
                            std::size_t k, sim::TrialOptions trial, const ProxyCheck& check, const Rng& errors) {
  check.validate();
  trial = lift_test(trial);
  Rng rng(0);  // grasp i's wrist errors, drawn in order from errors.split(i)
  return choose_by_trials(std::min(k, grasps.size()), check.trials(), [&](std::size_t i, int j) {
    if (j == 0) rng = errors.split(static_cast<std::uint64_t>(i));
    const formats::Grasp g =
        j == 0 ? grasps[i] : formats::with_wrist_error(grasps[i], formats::random_wrist_error(check.error_m, check.error_rad, rng));
    return sim::run_trial(hand, proxy, g, trial).success_lift;
  });
}

std::optional<objects::Object> proxy_or_none(const cloud::PointCloud& cloud, const objects::ProxyOptions& options) {
  try {
    return objects::proxy_from_cloud(cloud, options);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

}  // namespace basin::choice

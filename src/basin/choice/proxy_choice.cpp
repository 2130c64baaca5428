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
  if (!(margin >= 0 && margin <= 1)) bad("margin", "in [0, 1]", std::to_string(margin));
  if (!(light >= 0 && light <= 1)) bad("light", "in [0, 1]", std::to_string(light));
}

double lift_margin(const sim::TrialResult& result, const sim::TrialOptions& trial) {
  if (!result.success_lift) return std::numeric_limits<double>::infinity();
  return std::max(result.displacement_m / trial.max_displacement, result.rotation_deg / trial.max_rotation_deg);
}

ProxyChoice choose_by_trials(std::size_t k, int per_grasp, double margin,
                             const std::function<ProxyTrial(std::size_t, int)>& run) {
  ProxyChoice choice;
  auto done = [&] { return choice.score == per_grasp && (margin <= 0 || choice.margin < margin); };
  for (std::size_t i = 0; i < k && !done(); ++i) {
    int score = 0;
    double worst = 0.0;
    bool out = false;  // this grasp can no longer be chosen: its last trials are skipped
    for (int j = 0; j < per_grasp && !out; ++j) {
      const ProxyTrial t = run(i, j);
      ++choice.tried;
      if (t.lift) ++score;
      worst = std::max(worst, t.lift ? t.margin : std::numeric_limits<double>::infinity());
      const int most = score + per_grasp - 1 - j;  // its score if every trial left lifts
      // Ties go to the better rank (the best so far) unless a margin breaks them.
      out = j + 1 < per_grasp && choice.score > 0 &&
            (most < choice.score || (most == choice.score && (margin <= 0 || worst >= choice.margin)));
    }
    if (out) continue;
    if (score > choice.score || (margin > 0 && score > 0 && score == choice.score && worst < choice.margin)) {
      choice.index = i;
      choice.score = score;
      choice.margin = worst;
    }
  }
  return choice;
}

sim::TrialOptions lift_test(sim::TrialOptions trial) {
  trial.disturbances = false;
  trial.record_interval = 0.0;
  return trial;
}

ProxyChoice choose_on_proxy(const hand::HandModel& hand, const objects::Object& proxy, const std::vector<sim::Grasp>& grasps,
                            std::size_t k, sim::TrialOptions trial, const ProxyCheck& check, const Rng& errors) {
  check.validate();
  trial = lift_test(trial);
  objects::Object light;  // the light copy (check.light > 0): the same shapes, a fraction of the mass
  if (check.light > 0) {
    light = proxy;
    light.mass_kg *= check.light;
    light.inertia *= check.light;
  }
  Rng rng(0);  // grasp i's wrist errors, drawn in order from errors.split(i)
  return choose_by_trials(std::min(k, grasps.size()), check.trials(), check.margin, [&](std::size_t i, int j) {
    if (j == 0) rng = errors.split(static_cast<std::uint64_t>(i));
    const bool on_light = check.light > 0 && j == 1 + check.errors;
    const sim::Grasp g = j == 0 || on_light
                             ? grasps[i]
                             : sim::with_wrist_error(grasps[i], sim::random_wrist_error(check.error_m, check.error_rad, rng));
    const sim::TrialResult r = sim::run_trial(hand, on_light ? light : proxy, g, trial);
    return ProxyTrial{r.success_lift, lift_margin(r, trial)};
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

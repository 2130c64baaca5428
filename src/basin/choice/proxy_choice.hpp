// basin/choice/proxy_choice.hpp — choosing among grasps by trying them on a proxy body.
//
// The planner ranks grasps by their likelihood (Eq. 24); it cannot know whether a grasp
// lifts the object. A proxy body guessed from the same cloud (objects/proxy.hpp) can be
// tried instead: each grasp, as it would be executed, is run through the lift test
// (sim::run_trial without its disturbances), as planned and optionally under wrist errors,
// and the grasp that lifts it most often is chosen, ties to the better rank. Past the paper
// (it executes the best grasp); why: docs/decisions.md.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "basin/cloud/mesh.hpp"
#include "basin/core/rng.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/objects/proxy.hpp"
#include "basin/sim/trial.hpp"

namespace basin::choice {

/// How hard the choice tries each grasp on the proxy (choose_on_proxy): besides the planned
/// trial, `errors` trials with the whole wrist trajectory moved by exactly error_m and turned
/// by error_rad (formats::WristError): a grasp that lifts the proxy only when executed exactly as
/// planned is a coin (docs/history.md). Defaults: none; the size when errors > 0 is 3 mm and
/// 2 degrees. The refinement's trials use 2 errors (ChoiceOptions::refine); the verification's
/// are the plain check.
struct ProxyCheck {
  int errors = 0;
  double error_m = 0.003;
  double error_rad = 2.0 * 3.14159265358979323846 / 180.0;
  /// Trials per grasp: 1 (as planned) + errors.
  int trials() const { return 1 + errors; }
  /// Throws std::invalid_argument naming the field (as `name`.field) and the value.
  void validate(const std::string& name = "ProxyCheck") const;
};

/// The choice on the proxy: the first k of `grasps` (each as it will be executed) tried in
/// rank order on `proxy` under `trial` with its disturbances off (the lift test), each once as
/// planned and, with `check.errors` = E > 0, E more times with a wrist error of exactly
/// check.error_m and check.error_rad (formats::random_wrist_error; grasp i's errors drawn in order
/// from errors.split(i)). A grasp's score is how many of its 1 + E trials lifted the proxy;
/// the choice is the highest score, ties to the better rank (so with E = 0: the first that
/// lifts it), and the trials stop once a grasp scores 1 + E. nullopt when no trial lifted it.
struct ProxyChoice {
  std::optional<std::size_t> index;
  int score = 0;  ///< the chosen grasp's lifts (0 when none)
  int tried = 0;  ///< proxy trials run
};

/// choose_on_proxy's rule on given outcomes: grasps 0..k-1 in order, each by `per_grasp`
/// trials run(i, j) (whether trial j of grasp i lifted), called in the order j = 0 (as
/// planned), 1, ..., per_grasp - 1; it stops as documented above. A grasp's last trials are
/// also skipped once it can no longer be chosen (even if they all lifted it would not beat the
/// best so far: a lower score, or the same score, which goes to the better rank): the same
/// choice for fewer trials, `tried` counting those run. choose_on_proxy is this with run = a
/// proxy trial.
ProxyChoice choose_by_trials(std::size_t k, int per_grasp, const std::function<bool(std::size_t, int)>& run);

ProxyChoice choose_on_proxy(const hand::HandModel& hand, const objects::Object& proxy, const std::vector<formats::Grasp>& grasps,
                            std::size_t k, sim::TrialOptions trial, const ProxyCheck& check = {}, const Rng& errors = Rng(0));

/// The proxy guessed from `cloud` (objects::proxy_from_cloud with `options`), or nullopt for a
/// cloud no proxy can be made of (too few points, no circle, a profile the wall builder
/// refuses).
std::optional<objects::Object> proxy_or_none(const cloud::PointCloud& cloud, const objects::ProxyOptions& options);

/// `trial` as the proxy trials run it: the lift test (no disturbances), nothing recorded.
sim::TrialOptions lift_test(sim::TrialOptions trial);

}  // namespace basin::choice

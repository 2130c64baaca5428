// basin/choice/proxy_choice.hpp — choosing among grasps by trying them on a proxy body.
//
// The planner ranks grasps by their likelihood (Eq. 24); it cannot know whether a grasp
// lifts the object. A proxy body guessed from the same cloud (objects/proxy.hpp) can be
// tried instead: each grasp, as it would be executed, is run through the lift test
// (sim::run_trial without its disturbances), as planned and optionally under wrist errors
// and on a light copy of the proxy, and the grasp that lifts it most often is chosen, ties to
// the better rank. Past the paper (it executes the best grasp); why: docs/decisions.md.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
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
/// by error_rad (sim::WristError): a grasp that lifts the proxy only when executed exactly as
/// planned is a coin (docs/history.md). Defaults: none; the size when errors > 0 is 3 mm and
/// 2 degrees. Measured on the dev set for the verification (2 errors: +5/−4 of 72 paired
/// trials against none) and not adopted there (docs/decisions.md).
///
/// `margin` (an experiment; 0, off, by default): a trial's margin is how close its
/// hold came to the lift test's limits, max(displacement / max_displacement, rotation /
/// max_rotation_deg) (in [0, 1) for a lift; a trial that does not lift has none), and a grasp's
/// is the worst of its trials'. With margin m > 0 a grasp that lifts every time stops the
/// search only if its margin is below m, and between grasps of one score the smaller margin
/// wins (ties to the better rank): a plan whose proxy turned 12 degrees in the hand is kept
/// only if no neighbour holds it stiller (on the dev audits, a proxy that re-seated in the hand
/// foretold an object that re-seated past the limit: docs/decisions.md).
///
/// `light` (an experiment; 0, off, by default): one more trial per grasp, as
/// planned, on a copy of the proxy whose mass (and inertia) is `light` times the proxy's, in
/// (0, 1]: a view gives no weight, and the prior's one mass cannot stand for both a heavy body
/// (which a weak grasp drops) and a light one (which the closing fingers push away before they
/// hold it). A grasp then scores out of 2 + errors.
struct ProxyCheck {
  int errors = 0;
  double error_m = 0.003;
  double error_rad = 2.0 * 3.14159265358979323846 / 180.0;
  double margin = 0.0;
  double light = 0.0;
  /// Trials per grasp: 1 (as planned) + errors + (1 with light > 0).
  int trials() const { return 1 + errors + (light > 0 ? 1 : 0); }
  /// Throws std::invalid_argument naming the field (as `name`.field) and the value.
  void validate(const std::string& name = "ProxyCheck") const;
};

/// The choice on the proxy: the first k of `grasps` (each as it will be executed) tried in
/// rank order on `proxy` under `trial` with its disturbances off (the lift test), each once as
/// planned and, with `check.errors` = E > 0, E more times with a wrist error of exactly
/// check.error_m and check.error_rad (sim::random_wrist_error; grasp i's errors drawn in order
/// from errors.split(i)), then with check.light > 0 once more as planned on the light copy. A
/// grasp's score is how many of its check.trials() (1 + E without light) trials lifted the
/// proxy; the choice is the highest score, ties to the better rank (so with E = 0: the first
/// that lifts it), and the trials stop once a grasp scores check.trials(). nullopt when no
/// trial lifted it. With check.margin > 0 a grasp of that full score stops them only if its
/// margin is below check.margin, and one score's ties go to the smaller margin first
/// (ProxyCheck).
struct ProxyChoice {
  std::optional<std::size_t> index;
  int score = 0;  ///< the chosen grasp's lifts (0 when none)
  int tried = 0;  ///< proxy trials run
  /// the chosen grasp's margin (ProxyCheck::margin: the worst of its trials'; +inf when one
  /// of them did not lift, NaN when none was chosen)
  double margin = std::numeric_limits<double>::quiet_NaN();
};

/// One proxy trial's outcome as choose_by_trials sees it: lifted, and its margin (ProxyCheck).
struct ProxyTrial {
  bool lift = false;
  double margin = std::numeric_limits<double>::infinity();
};

/// The margin of a lift test's verdict under `trial`'s limits (ProxyCheck::margin); +inf when
/// it did not lift.
double lift_margin(const sim::TrialResult& result, const sim::TrialOptions& trial);

/// choose_on_proxy's rule on given outcomes: grasps 0..k-1 in order, each by `per_grasp`
/// trials run(i, j), called in the order j = 0 (as planned), 1, ..., per_grasp - 1, with
/// ProxyCheck::margin `margin`; it stops as documented above. A grasp's last trials are also
/// skipped once it can no longer be chosen (even if they all lifted it would not beat the best
/// so far: a lower score, or the same score, which goes to the better rank, or with margin > 0
/// to a margin no larger): the same choice for fewer trials, `tried` counting those run.
/// choose_on_proxy is this with run = a proxy trial.
ProxyChoice choose_by_trials(std::size_t k, int per_grasp, double margin,
                             const std::function<ProxyTrial(std::size_t, int)>& run);

ProxyChoice choose_on_proxy(const hand::HandModel& hand, const objects::Object& proxy, const std::vector<sim::Grasp>& grasps,
                            std::size_t k, sim::TrialOptions trial, const ProxyCheck& check = {}, const Rng& errors = Rng(0));

/// The proxy guessed from `cloud` (objects::proxy_from_cloud with `options`), or nullopt for a
/// cloud no proxy can be made of (too few points, no circle, a profile the wall builder
/// refuses).
std::optional<objects::Object> proxy_or_none(const cloud::PointCloud& cloud, const objects::ProxyOptions& options);

/// `trial` as the proxy trials run it: the lift test (no disturbances), nothing recorded.
sim::TrialOptions lift_test(sim::TrialOptions trial);

}  // namespace basin::choice

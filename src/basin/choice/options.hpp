// basin/choice/options.hpp — what the choice after inference does, and how its trials run.
//
// Three steps may follow inference before a plan is executed (all past the paper, all off by
// default, so that the defaults are the paper's "execute the best grasp"; the `basin`
// command's defaults turn on the verification and the refinement: cli::kDefaultVerifyTop,
// cli::kDefaultRefineMetres; why: docs/decisions.md):
//   * the verification: the first ranked grasps, each tried (lift test only) on a proxy body
//     guessed from the trial's cloud; the first that lifts it is executed;
//   * the candidate audit (a diagnostic that changes no choice): each of the first ranked
//     grasps also tried once on the proxy and on the object itself, so that choice rules can
//     be scored offline;
//   * the local refinement: the plan about to be executed and copies of it moved about its
//     final wrist pose, tried on the proxy; the one that lifts it most often is executed.
#pragma once

#include <functional>
#include <string>
#include <utility>

#include "basin/choice/proxy_choice.hpp"
#include "basin/core/rng.hpp"
#include "basin/objects/proxy.hpp"
#include "basin/sim/trial.hpp"

namespace basin::choice {

/// The choice after inference's settings, one struct for the three steps. validate() throws
/// std::invalid_argument naming the field and the value.
struct ChoiceOptions {
  /// The verification (0, off: the best grasp is executed): the first verify_top candidates
  /// (candidate_ranks) are each tried once, as planned, lift test only, on a proxy body
  /// guessed from the trial's cloud (objects::proxy_from_cloud with `proxy`), in rank order
  /// (choose_on_proxy with the plain check), and the first that lifts it is executed; if none
  /// does, the best is. The proxy trials use the trial options without their disturbances; the
  /// execution's error (if any) is not applied to them. Capped by the ranked list's length.
  int verify_top = 0;
  /// The proxy body guessed from the cloud, for the verification, the audit and the refinement.
  objects::ProxyOptions proxy;
  /// The candidate audit (a diagnostic that changes no choice; 0, off, by default): the first
  /// audit_top candidates, each as it would be executed, are also tried once, lift test only,
  /// on the proxy (as the verification builds it) and on the placed object itself
  /// (audit_candidates). Capped by the ranked list's length.
  int audit_top = 0;
  /// The local refinement (0, off, by default; the CLI's is cli::kDefaultRefineMetres): the
  /// plan about to be executed (the verification's choice, else the best grasp) and six copies
  /// of it with the whole wrist trajectory moved by +-refine_offset_m along each axis of its
  /// final wrist frame (refinement_variants) are tried on the proxy, each as planned and under
  /// refine.errors wrist errors of refine.error_m / error_rad (choose_on_proxy), and the one
  /// that lifts the proxy most often is executed, ties to the plan itself (so the trials stop
  /// at once if it lifts the proxy every time). The idea: a verdict often flips under
  /// millimetres, so prefer a plan whose neighbourhood lifts the guessed body. No proxy: no
  /// refinement. Finite and >= 0.
  double refine_offset_m = 0.0;
  /// The refinement's trials (2 wrist errors each).
  ProxyCheck refine{2};

  bool verifies() const { return verify_top > 0; }
  bool audits() const { return audit_top > 0; }
  bool refines() const { return refine_offset_m > 0; }
  /// Whether any step runs (else the best grasp is executed as it is).
  bool any() const { return verifies() || audits() || refines(); }
  void validate() const;
};

/// How the trial's plan will be executed, which the choice's proxy trials imitate, and where
/// their wrist errors come from.
struct Execution {
  /// The trial's options; the proxy trials run its lift test (lift_test).
  sim::TrialOptions trial;
  /// How a plan's motor signal is executed (the plans the choice is given and returns hold
  /// the recorded signal).
  formats::MotorProfile motor_profile = formats::MotorProfile::kCloseAfterArrival;
  /// How a plan is kept before it is executed (e.g. written to its file and read back); empty:
  /// as it is. The candidates pass through it before they are tried, the executed plan before
  /// it is returned (the refinement's variants are tried as moved from the kept plan).
  std::function<formats::Grasp(formats::Grasp)> keep;
  /// The refinement's wrist errors (variant i's from refine_errors.split(i)).
  Rng refine_errors{0};

  /// `plan` through `keep`.
  formats::Grasp kept(formats::Grasp plan) const { return keep ? keep(std::move(plan)) : plan; }
  /// `plan` (recorded motor signal) as it would be executed: kept, then the motor profile applied.
  formats::Grasp executed(const formats::Grasp& plan) const { return formats::with_motor_profile(kept(plan), motor_profile); }
};

}  // namespace basin::choice

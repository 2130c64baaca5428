// basin/choice/refinement.hpp — the local refinement: a plan's neighbours tried on the proxy.
//
// A verdict often flips under millimetres of the wrist's final pose. The refinement tries
// the plan about to be executed and copies of it moved along the axes of its final wrist
// frame on the proxy body, and executes the copy that lifts the proxy most often, ties to the
// plan itself (ChoiceOptions::refine_offset_m; why: docs/decisions.md).
#pragma once

#include <vector>

#include "basin/choice/options.hpp"
#include "basin/choice/proxy_choice.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/trial.hpp"

namespace basin::choice {

/// The local refinement's plans (ChoiceOptions::refine_offset_m): `grasp` itself, then
/// `grasp` with its whole wrist trajectory moved (formats::with_wrist_error, no turn) by +offset_m
/// and -offset_m along the x, then y, then z axis of its final wrist frame (7 variants).
/// Throws std::invalid_argument for an invalid grasp or an offset that is not finite and >= 0.
std::vector<formats::Grasp> refinement_variants(const formats::Grasp& grasp, double offset_m);

/// refinement_variants' indices: 0 is the plan itself, 1..kMaxRefinementVariant the moves;
/// refinement_variant_name gives the names by index ("the plan itself", "+x", …, "-z").
inline constexpr int kMaxRefinementVariant = 6;
const char* refinement_variant_name(int index);

/// The refinement's outcome: the variant chosen (its index in refinement_variants; 0, the plan
/// itself, also when none lifted the proxy), the proxy trials run, and the variant (the
/// recorded motor signal, as moved: not yet kept).
struct Refinement {
  int index = 0;
  int tried = 0;
  formats::Grasp plan;
};

/// The refinement of `plan` (the recorded motor signal, as kept) on `proxy`: its
/// refinement_variants under options.refine_offset_m, each executed with
/// execution.motor_profile, chosen among by choose_on_proxy under options.refine with the
/// errors of execution.refine_errors.
Refinement refine_on_proxy(const hand::HandModel& hand, const objects::Object& proxy, const formats::Grasp& plan,
                           const ChoiceOptions& options, const Execution& execution);

}  // namespace basin::choice

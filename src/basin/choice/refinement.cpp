#include "basin/choice/refinement.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace basin::choice {

std::vector<formats::Grasp> refinement_variants(const formats::Grasp& grasp, double offset_m) {
  grasp.validate();
  if (!(offset_m >= 0) || !std::isfinite(offset_m))
    throw std::invalid_argument("refinement_variants: the offset must be finite and >= 0, got " + std::to_string(offset_m));
  const Eigen::Matrix3d axes = grasp.wrist_trajectory.back().world_T_wrist.rotation.toRotationMatrix();
  std::vector<formats::Grasp> out{grasp};
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {1.0, -1.0}) {
      formats::WristError move;
      move.shift = sign * offset_m * axes.col(axis);
      out.push_back(formats::with_wrist_error(grasp, move));
    }
  return out;
}

const char* refinement_variant_name(int index) {
  static const char* const kNames[] = {"the plan itself", "+x", "-x", "+y", "-y", "+z", "-z"};
  static_assert(sizeof kNames / sizeof kNames[0] == kMaxRefinementVariant + 1);
  if (index < 0 || index > kMaxRefinementVariant)
    throw std::invalid_argument("refinement_variant_name: no variant " + std::to_string(index));
  return kNames[index];
}

Refinement refine_on_proxy(const hand::HandModel& hand, const objects::Object& proxy, const formats::Grasp& plan,
                           const ChoiceOptions& options, const Execution& execution) {
  std::vector<formats::Grasp> moves = refinement_variants(plan, options.refine_offset_m);
  std::vector<formats::Grasp> variants;  // each as it would be executed
  for (const formats::Grasp& g : moves) variants.push_back(formats::with_motor_profile(g, execution.motor_profile));
  const ProxyChoice best =
      choose_on_proxy(hand, proxy, variants, variants.size(), execution.trial, options.refine, execution.refine_errors);
  Refinement out;
  out.index = static_cast<int>(best.index.value_or(0));
  out.tried = best.tried;
  out.plan = std::move(moves[static_cast<std::size_t>(out.index)]);
  return out;
}

}  // namespace basin::choice

#include "basin/choice/options.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace basin::choice {

void ChoiceOptions::validate() const {
  auto bad = [](const char* field, const char* rule, const std::string& value) {
    throw std::invalid_argument(std::string("choice: ") + field + " must be " + rule + ", got " + value);
  };
  if (verify_top < 0) bad("verify_top", ">= 0", std::to_string(verify_top));
  verify.validate("choice: verify");
  if (verify_per_type < 0) bad("verify_per_type", ">= 0", std::to_string(verify_per_type));
  proxy.validate();
  if (audit_top < 0) bad("audit_top", ">= 0", std::to_string(audit_top));
  if (!(refine_offset_m >= 0) || !std::isfinite(refine_offset_m))
    bad("refine_offset_m", "finite and >= 0", std::to_string(refine_offset_m));
  if (!(refine_turn_rad >= 0) || !(refine_turn_rad < static_cast<double>(EIGEN_PI)))
    bad("refine_turn_rad", "finite and in [0, pi)", std::to_string(refine_turn_rad));
  if (refine_turn_rad > 0 && !(refine_offset_m > 0))
    throw std::invalid_argument("choice: refine_turn_rad " + std::to_string(refine_turn_rad) +
                                " without refine_offset_m (the turns extend the refinement's moves)");
  refine.validate("choice: refine");
}

infer::InferOptions inference_for(infer::InferOptions infer, const ChoiceOptions& options) {
  if (options.verify_per_type > 0) infer.top = std::numeric_limits<int>::max();  // truncation only: the ranking is the same
  return infer;
}

}  // namespace basin::choice

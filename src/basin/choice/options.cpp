#include "basin/choice/options.hpp"

#include <cmath>
#include <stdexcept>

namespace basin::choice {

void ChoiceOptions::validate() const {
  auto bad = [](const char* field, const char* rule, const std::string& value) {
    throw std::invalid_argument(std::string("choice: ") + field + " must be " + rule + ", got " + value);
  };
  if (verify_top < 0) bad("verify_top", ">= 0", std::to_string(verify_top));
  proxy.validate();
  if (audit_top < 0) bad("audit_top", ">= 0", std::to_string(audit_top));
  if (!(refine_offset_m >= 0) || !std::isfinite(refine_offset_m))
    bad("refine_offset_m", "finite and >= 0", std::to_string(refine_offset_m));
  refine.validate("choice: refine");
}

}  // namespace basin::choice

#include "basin/sim/judge.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace basin::sim {
namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (ok) return;
  char buf[160];
  std::snprintf(buf, sizeof buf, "judge ranges: %s must be %s, got %g", field, rule, value);
  throw std::invalid_argument(buf);
}

}  // namespace

void JudgeRanges::validate() const {
  require(std::isfinite(friction_min) && friction_min > 0, "friction_min", friction_min, "finite and > 0");
  require(std::isfinite(friction_max) && friction_max >= friction_min, "friction_max", friction_max,
          "finite and >= friction_min");
  require(std::isfinite(mass_fraction) && mass_fraction >= 0 && mass_fraction < 1, "mass_fraction", mass_fraction,
          "in [0, 1)");
  require(std::isfinite(com_offset) && com_offset >= 0, "com_offset", com_offset, "finite and >= 0");
  require(std::isfinite(pad_max) && pad_max >= 0, "pad_max", pad_max, "finite and >= 0");
  require(std::isfinite(wrist_error_m) && wrist_error_m >= 0, "wrist_error_m", wrist_error_m, "finite and >= 0");
  require(std::isfinite(wrist_error_deg) && wrist_error_deg >= 0, "wrist_error_deg", wrist_error_deg,
          "finite and >= 0");
}

JudgeDraw draw_judge(const JudgeRanges& ranges, Rng& rng) {
  ranges.validate();
  JudgeDraw d;
  d.friction = rng.uniform(ranges.friction_min, ranges.friction_max);
  d.mass_scale = rng.uniform(1.0 - ranges.mass_fraction, 1.0 + ranges.mass_fraction);
  for (int a = 0; a < 3; ++a) d.com_offset[a] = rng.uniform(-ranges.com_offset, ranges.com_offset);
  d.pad_rolling = rng.uniform(0.0, ranges.pad_max);
  d.pad_spinning = rng.uniform(0.0, ranges.pad_max);
  d.wrist = formats::random_wrist_error(ranges.wrist_error_m, ranges.wrist_error_deg * M_PI / 180.0, rng);
  return d;
}

objects::Object judged_object(objects::Object object, const JudgeDraw& draw) {
  object.mass_kg *= draw.mass_scale;
  object.inertia *= draw.mass_scale;
  object.centre_of_mass += draw.com_offset;
  return object;
}

TrialOptions judged_options(TrialOptions options, const JudgeDraw& draw) {
  options.world.friction = draw.friction;
  options.world.pad_rolling_friction = draw.pad_rolling;
  options.world.pad_spinning_friction = draw.pad_spinning;
  return options;
}

formats::Grasp judged_grasp(const formats::Grasp& grasp, const JudgeDraw& draw) { return formats::with_wrist_error(grasp, draw.wrist); }

std::string describe(const JudgeDraw& draw) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "friction %.2f | mass x%.2f | com (%+.1f %+.1f %+.1f) mm | pads %.1f/%.1f mm | wrist %.1f mm %.1f deg",
                draw.friction, draw.mass_scale, 1000 * draw.com_offset.x(), 1000 * draw.com_offset.y(),
                1000 * draw.com_offset.z(), 1000 * draw.pad_rolling, 1000 * draw.pad_spinning,
                1000 * draw.wrist.shift.norm(), draw.wrist.rotation.norm() * 180.0 / M_PI);
  return buf;
}

}  // namespace basin::sim

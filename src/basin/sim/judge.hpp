// basin/sim/judge.hpp — the randomised judge: a trial's physics drawn per trial.
//
// The planner chooses its grasp with trials of its own (the verification and the refinement
// on a proxy body), on the same simulator with the nominal physics. A verdict given by that
// same physics rewards fitting it. The randomised judge executes the chosen grasp once under
// physics and an execution error drawn for that trial, from stated ranges, that the planner
// never sees:
//
//   hand–object Coulomb friction μ     uniform in [friction_min, friction_max]   (0.5–1.0;
//                                      the pads' nominal 1.0 at the top)
//   the object's mass                  × uniform in [1 − mass_fraction, 1 + mass_fraction]
//                                      (±25 %; the inertia scales with it)
//   the object's centre of mass        + uniform in [−com_offset, com_offset] per object axis
//                                      (±5 mm; the inertia about it kept)
//   the pads' rolling and spinning     each uniform in [0, pad_max] (0–6 mm; nominal 3 mm)
//   resistance
//   an error of execution              the whole wrist trajectory moved by exactly
//                                      wrist_error_m (2 mm) and turned by exactly
//                                      wrist_error_deg (1°) about its final position, in
//                                      uniformly drawn directions (formats' WristError)
//
// in that order from one stream: draw_judge(ranges, rng) consumes nothing else, so a trial's
// draw is a pure function of the stream its caller gives it (the experiment gives each
// object and placement its own). The nominal judge is the trial as it was: no draw.
#pragma once

#include <string>

#include <Eigen/Core>

#include "basin/core/rng.hpp"
#include "basin/formats/grasp_plan.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/trial.hpp"

namespace basin::sim {

/// The ranges of the header comment. Each finite; friction 0 < min ≤ max; mass_fraction in
/// [0, 1); the rest ≥ 0.
struct JudgeRanges {
  double friction_min = 0.5;
  double friction_max = 1.0;
  double mass_fraction = 0.25;
  double com_offset = 0.005;      ///< m, per object axis
  double pad_max = 0.006;         ///< m, rolling and spinning each
  double wrist_error_m = 0.002;
  double wrist_error_deg = 1.0;
  /// Throws std::invalid_argument naming the field and the value.
  void validate() const;
};

/// One trial's draw.
struct JudgeDraw {
  double friction = 1.0;
  double mass_scale = 1.0;
  Eigen::Vector3d com_offset = Eigen::Vector3d::Zero();  ///< object frame, m
  double pad_rolling = 0.003;                            ///< m
  double pad_spinning = 0.003;                           ///< m
  formats::WristError wrist;
};

/// Draws in the header comment's order from `rng` (ranges validated first).
JudgeDraw draw_judge(const JudgeRanges& ranges, Rng& rng);

/// `object` with the draw's mass (inertia scaled with it) and centre of mass.
objects::Object judged_object(objects::Object object, const JudgeDraw& draw);
/// `options` with the draw's hand–object friction and pad resistances.
TrialOptions judged_options(TrialOptions options, const JudgeDraw& draw);
/// `grasp` with the draw's error of execution.
formats::Grasp judged_grasp(const formats::Grasp& grasp, const JudgeDraw& draw);

/// One line without commas or semicolons (a CSV cell as it is, a CMake list element):
/// "friction 0.73 | mass x1.12 | com (+1.2 -3.4 +0.5) mm | pads 4.1/0.8 mm | wrist 2.0 mm 1.0 deg".
std::string describe(const JudgeDraw& draw);

}  // namespace basin::sim

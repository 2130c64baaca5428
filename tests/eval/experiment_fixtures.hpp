// Options of the experiment's tests: cheap trials of the random baseline and of inference.
#pragma once

#include <cstdint>

#include "basin/eval/experiment.hpp"

namespace basin::eval {

// Two placements per object of the random baseline, lift test only: a cheap evaluate.
inline EvaluationOptions random_lift_options(std::uint64_t seed) {
  EvaluationOptions o;
  o.planner = Planner::kRandom;
  o.placements = 2;
  o.trial.disturbances = false;
  o.seed = seed;
  o.judge = false;  // the judge's own test turns it on
  return o;
}

// Inferred trials at a small workload (200 seeds a type, 1 000 query kernels, 20 annealing
// steps, one selection step) and a short lift test: seconds a trial, for tests of the loop.
inline EvaluationOptions small_inference_options(int placements) {
  EvaluationOptions o;
  o.infer.seeds = 200;
  o.infer.query.kernels = 1000;
  o.infer.steps = 20;
  o.infer.selection_steps = {1};
  o.trial.disturbances = false;
  o.trial.hold_duration = 0.2;
  o.trial.lift_duration = 0.2;
  o.placements = placements;
  o.judge = false;  // the judge's own test turns it on
  return o;
}

}  // namespace basin::eval

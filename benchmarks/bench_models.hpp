// benchmarks/bench_models.hpp — the grasp models the inference benchmarks run on (header only).
//
// In this order of preference: (1) the models.json named by the environment variable
// BASIN_INFER_MODELS, (2) learned from the shipped demonstrations (data/demos/demos.json) if
// they exist, (3) synthetic models (tests/infer/synthetic_models.hpp). `source` says which.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include "../tests/infer/synthetic_models.hpp"
#include "basin/core/io.hpp"
#include "basin/learn/learner.hpp"

namespace basin::bench {

inline learn::GraspModels benchmark_models(const hand::HandModel& hand, std::string& source) {
  const char* env = std::getenv("BASIN_INFER_MODELS");
  const std::string demos = data_path("demos/demos.json");
  if (env && *env) {
    source = std::string("models ") + env;
    return learn::load_models(env);
  }
  if (std::filesystem::exists(demos)) {
    source = "learned from data/demos";
    return learn::learn_models(data_path("demos"), hand);
  }
  source = "synthetic models";
  return infer::testing::synthetic_models(hand);
}

}  // namespace basin::bench

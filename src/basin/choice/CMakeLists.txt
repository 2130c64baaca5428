# basin::choice — the choice after inference: which ranked grasp a trial executes (the
# verification on a proxy body, the candidate audit, the local refinement). Between infer and
# eval: `basin infer --verify` and the experiment both call it.
basin_add_module(NAME choice
  SOURCES proxy_choice.cpp options.cpp refinement.cpp audit.cpp choice.cpp
  PUBLIC_DEPS basin::core basin::cloud basin::objects basin::hand basin::sim basin::infer)

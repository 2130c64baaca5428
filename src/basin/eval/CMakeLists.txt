# basin::eval — the grasp-transfer experiment (sense → infer → execute) shared by
# basin evaluate, basin reproduce and basin bench.
basin_add_module(NAME eval
  SOURCES evaluation.cpp
  PUBLIC_DEPS basin::core basin::cloud basin::objects basin::hand basin::sim basin::learn basin::infer
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

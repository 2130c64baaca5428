# basin::eval — the grasp-transfer experiment (sense → infer → choose → execute) shared by
# basin evaluate, basin reproduce and basin bench: the driver, the baselines, the success
# rates, the results files and kept plans, the scenes.
basin_add_module(NAME eval
  SOURCES experiment.cpp baselines.cpp statistics.cpp records.cpp scene.cpp
  PUBLIC_DEPS basin::core basin::cloud basin::objects basin::hand basin::sim basin::learn basin::infer basin::choice
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

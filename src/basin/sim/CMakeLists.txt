# basin::sim — the ODE world (table, object, adaptive-synergy hand), grasp trials, grasp
# plans, the scripted teacher and the demonstration set. ODE and nlohmann stay private:
# the public headers speak Eigen and basin's own types.
basin_add_module(NAME sim
  SOURCES hand_layout.cpp world.cpp grasp_plan.cpp trial.cpp demo_set.cpp teacher.cpp
  PUBLIC_DEPS basin::core basin::hand basin::objects basin::cloud
  PRIVATE_DEPS PkgConfig::ODE nlohmann_json::nlohmann_json)

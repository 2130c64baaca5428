# basin::sim — the ODE world (table, object, adaptive-synergy hand), grasp trials and the
# scripted teacher; what they read and write (grasp plans, the demonstration set) is
# basin::formats. ODE and nlohmann stay private: the public headers speak Eigen and
# basin's own types.
basin_add_module(NAME sim
  SOURCES hand_layout.cpp world.cpp world_hand.cpp world_object.cpp world_contacts.cpp world_step.cpp trial.cpp judge.cpp teacher.cpp
  PUBLIC_DEPS basin::core basin::hand basin::objects basin::cloud basin::formats
  PRIVATE_DEPS PkgConfig::ODE nlohmann_json::nlohmann_json)

# tests/sim: the ODE world and the adaptive synergy, grasp trials, the teacher and the
# shipped demonstration set's grasps. Trials are short where they can be (see each test).
basin_add_test(NAME test_sim
  SOURCES test_world.cpp test_trial.cpp test_rest_rule.cpp test_demos.cpp test_parallel_meshes.cpp
  LIBS basin::sim
  LABELS sim)

# `basin execute` end to end.
if(TARGET basin)
  basin_add_test(NAME test_sim_cli SOURCES test_sim_cli.cpp LIBS basin::sim nlohmann_json::nlohmann_json LABELS "sim;cli")
  target_compile_definitions(test_sim_cli PRIVATE BASIN_EXE="$<TARGET_FILE:basin>")
  add_dependencies(test_sim_cli basin)
endif()

# The randomised judge's draw (no simulation).
basin_add_test(NAME test_judge SOURCES test_judge.cpp LIBS basin::sim LABELS sim)

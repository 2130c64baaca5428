# Tests of basin::hand. Ceres is linked here only (Jet derivatives against finite
# differences); the hand module itself never includes Ceres.
basin_add_test(NAME test_hand
  SOURCES test_hand_model.cpp test_kinematics.cpp test_synergy.cpp test_geometry.cpp test_bad_input.cpp
  LIBS basin::hand Ceres::ceres)

# End-to-end: run the `basin hand` command and check its JSON against forward kinematics.
if(TARGET basin)
  basin_add_test(NAME test_hand_cli SOURCES test_hand_cli.cpp LIBS basin::hand nlohmann_json::nlohmann_json)
  target_compile_definitions(test_hand_cli PRIVATE BASIN_EXE="$<TARGET_FILE:basin>")
  add_dependencies(test_hand_cli basin)
endif()

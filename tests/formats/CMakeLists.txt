# tests/formats: the grasp plan and the demonstration set (round trips, interpolation,
# motor profiles and wrist errors, hostile files) and the shared JSON helpers. The executable
# links basin::formats alone (nlohmann for building documents in the tests): the formats
# need no simulator.
basin_add_test(NAME test_formats
  SOURCES test_grasp_plan.cpp test_demo_set.cpp test_json_io.cpp
  LIBS basin::formats nlohmann_json::nlohmann_json
  LABELS formats)

# The libraries that read and write these formats without running the simulator load
# neither ODE nor basin::sim (ldd lists every library a binary loads, transitively); the
# simulator's own library is the control that ODE is seen where it is linked.
find_program(BASIN_LDD ldd)
if(BUILD_SHARED_LIBS AND BASIN_LDD)
  add_test(NAME formats.no_simulator
    COMMAND ${CMAKE_COMMAND} -DLDD=${BASIN_LDD}
            "-DFREE=$<TARGET_FILE:basin_formats>|$<TARGET_FILE:basin_learn>|$<TARGET_FILE:basin_infer>|$<TARGET_FILE:test_formats>"
            -DCONTROL=$<TARGET_FILE:basin_sim> -P ${CMAKE_CURRENT_SOURCE_DIR}/no_simulator.cmake)
  set_tests_properties(formats.no_simulator PROPERTIES LABELS formats)
endif()

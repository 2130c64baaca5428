basin_add_test(NAME test_eval SOURCES test_evaluation.cpp LIBS basin::eval nlohmann_json::nlohmann_json)
# basin reproduce end to end on one object with a small workload: the files, the table and the
# last line `success: N/M (P%) ... (paper: 12/15 (80%))`, and the trial's scene file.
add_test(NAME eval.cli_reproduce_small
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:basin> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/reproduce-small
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_reproduce.cmake)
set_tests_properties(eval.cli_reproduce_small PROPERTIES LABELS cli TIMEOUT 600)

basin_add_test(NAME test_optimizers SOURCES test_optimizers.cpp LIBS basin::optimizers)
# basin bench on a tiny workload (the CLI's optimiser comparison; needs the basin executable).
if(TARGET basin)
  add_test(NAME optimizers.cli_bench_small
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:basin> -DDEMOS=${PROJECT_SOURCE_DIR}/data/demos
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bench-small -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_bench.cmake)
  set_tests_properties(optimizers.cli_bench_small PROPERTIES LABELS cli TIMEOUT 300)
endif()

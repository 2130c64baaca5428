basin_add_test(NAME test_eval
  SOURCES test_statistics.cpp test_records.cpp test_scene.cpp test_experiment.cpp test_experiment_choice.cpp
  LIBS basin::eval nlohmann_json::nlohmann_json)
# basin reproduce end to end on one object with a small workload: the files, the table and the
# last line `success: lift N/M (P%), strict N/M (P%) under the randomised judge  (paper: 12/15 (80%))`,
# and the trial's scene file.
add_test(NAME eval.cli_reproduce_small
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:basin> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/reproduce-small
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_reproduce.cmake)
set_tests_properties(eval.cli_reproduce_small PROPERTIES LABELS cli TIMEOUT 1200)
# proxy_factorial (benchmarks/proxy_factorial.cpp) on the plan the small reproduce kept.
if(TARGET proxy_factorial)
  set_tests_properties(eval.cli_reproduce_small PROPERTIES FIXTURES_SETUP reproduce_small_plans)
  add_test(NAME eval.proxy_factorial
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:proxy_factorial> -DRUN=${CMAKE_CURRENT_BINARY_DIR}/reproduce-small
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/proxy-factorial -P ${CMAKE_CURRENT_SOURCE_DIR}/proxy_factorial.cmake)
  set_tests_properties(eval.proxy_factorial PROPERTIES LABELS cli TIMEOUT 600 FIXTURES_REQUIRED reproduce_small_plans)
endif()
# The results do not depend on --jobs (placements in parallel; each inference's threads).
add_test(NAME eval.cli_jobs_change_nothing
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:basin> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/reproduce-jobs
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_jobs.cmake)
set_tests_properties(eval.cli_jobs_change_nothing PROPERTIES LABELS cli TIMEOUT 900)
# The same run's verdicts against the ones expected of the method at its defaults.
set_tests_properties(eval.cli_jobs_change_nothing PROPERTIES FIXTURES_SETUP reproduce_jobs_run)
add_test(NAME eval.reproduce_same_verdicts
  COMMAND ${CMAKE_COMMAND} -DRUN=${CMAKE_CURRENT_BINARY_DIR}/reproduce-jobs/jobs1/reproduce.csv
          -DEXPECTED=${CMAKE_CURRENT_SOURCE_DIR}/expected/reproduce_verdicts.csv
          -P ${CMAKE_CURRENT_SOURCE_DIR}/same_verdicts.cmake)
set_tests_properties(eval.reproduce_same_verdicts PROPERTIES LABELS cli FIXTURES_REQUIRED reproduce_jobs_run)
# One method: basin evaluate gives reproduce's rows for the same objects.
add_test(NAME eval.evaluate_is_reproduce
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:basin> -DDEMOS=${PROJECT_SOURCE_DIR}/data/demos
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/evaluate-is-reproduce
          -DRUN=${CMAKE_CURRENT_BINARY_DIR}/reproduce-jobs/jobs1/reproduce.csv
          -P ${CMAKE_CURRENT_SOURCE_DIR}/evaluate_is_reproduce.cmake)
set_tests_properties(eval.evaluate_is_reproduce PROPERTIES LABELS cli TIMEOUT 900 FIXTURES_REQUIRED reproduce_jobs_run)

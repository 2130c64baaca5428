# One method: basin evaluate on two test objects gives the rows of basin reproduce for them
# (eval.cli_jobs_change_nothing's run: --objects jug,mug_round --seeds-per-type 300 --verify 2,
# every other option at its default), column for column but for the wall times, with models
# learned from the same shipped demonstrations.
include(${CMAKE_CURRENT_LIST_DIR}/csv_rows.cmake)
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${EXE} learn --demos ${DEMOS} --out ${OUT}/models RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "basin learn failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${EXE} evaluate --models ${OUT}/models --objects jug,mug_round --seeds-per-type 300 --verify 2
                        --out ${OUT}/evaluate.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "basin evaluate failed (${rc}):\n${out}\n${err}")
endif()
file(STRINGS ${OUT}/evaluate.csv evaluated)
list(LENGTH evaluated n)
if(NOT n EQUAL 3)
  message(FATAL_ERROR "expected a header and two rows from basin evaluate, got ${n} lines")
endif()
csv_expect_same_rows(${OUT}/evaluate.csv ${RUN} "basin evaluate against basin reproduce")

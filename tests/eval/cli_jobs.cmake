# basin reproduce on two objects with one job and with two (the placements in parallel, each
# inference on the hardware's threads): reproduce.csv must be the same byte for byte but for
# the wall times (csv_rows.cmake's csv_timings).
include(${CMAKE_CURRENT_LIST_DIR}/csv_rows.cmake)
function(run_reproduce jobs dir)
  file(REMOVE_RECURSE ${dir})
  execute_process(COMMAND ${EXE} reproduce --objects jug,mug_round --seeds-per-type 300 --verify 2 --no-scenes
                          --jobs ${jobs} --out ${dir}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "basin reproduce --jobs ${jobs} failed (${rc}):\n${out}\n${err}")
  endif()
endfunction()
run_reproduce(1 ${OUT}/jobs1)
run_reproduce(2 ${OUT}/jobs2)
file(STRINGS ${OUT}/jobs1/reproduce.csv one)
file(STRINGS ${OUT}/jobs2/reproduce.csv two)
list(LENGTH one n1)
list(LENGTH two n2)
if(NOT n1 EQUAL 3 OR NOT n2 EQUAL 3)
  message(FATAL_ERROR "expected a header and two rows, got ${n1} and ${n2} lines")
endif()
csv_expect_same_rows(${OUT}/jobs1/reproduce.csv ${OUT}/jobs2/reproduce.csv "--jobs 1 against --jobs 2")

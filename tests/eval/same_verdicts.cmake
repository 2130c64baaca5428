# The verdicts of eval.cli_jobs_change_nothing's run (basin reproduce --objects jug,mug_round
# --seeds-per-type 300 --verify 2, every other option at its default) against EXPECTED: what
# sensing saw (cloud_points), how many grasps inference ranked, which grasp was executed (type,
# example, its rank among the verified ones, the refinement's variant) and the verdicts under both
# judges (nominal and randomised). A change that moves any of them moves the method's results:
# it is a decision, to be made on the dev sets (docs/experiments.md), and this file is
# regenerated with it.
set(columns object placement cloud_points grasps grasp_type example success_lift success_strict held rank proxy_tried
            proxy_lifted refined refine_tried judged_lift judged_strict)
include(${CMAKE_CURRENT_LIST_DIR}/csv_rows.cmake)
file(STRINGS ${RUN} rows)
file(STRINGS ${EXPECTED} expected)
list(GET rows 0 header)
list(LENGTH rows n)
list(LENGTH expected m)
if(NOT n EQUAL m)
  message(FATAL_ERROR "${RUN} has ${n} lines, ${EXPECTED} ${m}")
endif()
math(EXPR last "${n} - 1")
foreach(r RANGE 1 ${last})
  list(GET rows ${r} row)
  list(GET expected ${r} want)
  csv_pick(got "${row}" "${header}" ${columns})
  if(NOT got STREQUAL want)
    string(REPLACE ";" "," names "${columns}")
    message(FATAL_ERROR "reproduce's verdicts moved (row ${r}):\n  ${names}\n  expected ${want}\n  got      ${got}")
  endif()
endforeach()

# basin bench end to end on a tiny workload: models learned from the shipped demonstrations,
# one object, two optimisers, one seed, the lift test only, one population per grasp type
# (--selection per-type, as the shipped optimiser tables; the default is across-types). Checks
# the summary's columns and rows, the trace files and their header, the printed table, and the
# usage errors (exit 2, one line naming the bad value, nothing written).
# cmake -DEXE=basin -DDEMOS=data/demos -DOUT=dir -P cli_bench.cmake
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${EXE} learn --demos ${DEMOS} --out ${OUT}/models RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "basin learn failed (${rc}):\n${out}\n${err}")
endif()
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects mug_round --optimizers sa,ceres --repetitions 1 --selection per-type --seed 3
                        --seeds-per-type 40 --query-kernels 300 --steps 60 --no-disturbances --out ${OUT}/bench
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "basin bench failed (${rc}):\n${out}\n${err}")
endif()
file(STRINGS ${OUT}/bench/summary.csv lines)
list(LENGTH lines n)
if(NOT n EQUAL 3)
  message(FATAL_ERROR "summary.csv has ${n} lines, expected a header and 2 rows:\n${lines}")
endif()
list(GET lines 0 header)
if(NOT header MATCHES "^optimizer,object,seed,evaluations,wall_s,best_nll,success_lift,success_strict,evals_to_sa_final,")
  message(FATAL_ERROR "summary.csv header: ${header}")
endif()
list(GET lines 1 sa)
list(GET lines 2 ceres)
# sa reaches its own final best within its budget; success columns are 1/0 (a trial ran).
if(NOT sa MATCHES "^sa,mug_round,3,[0-9]+,[0-9.]+,-?[0-9.e+-]+,[01],[01],[0-9]+,")
  message(FATAL_ERROR "sa row: ${sa}")
endif()
if(NOT ceres MATCHES "^ceres,mug_round,3,[0-9]+,[0-9.]+,-?[0-9.e+-]+,[01],[01],[0-9]*,")
  message(FATAL_ERROR "ceres row: ${ceres}")
endif()
foreach(opt sa ceres)
  set(trace ${OUT}/bench/traces/${opt}__mug_round__seed3.csv)
  if(NOT EXISTS ${trace})
    message(FATAL_ERROR "missing ${trace}")
  endif()
  file(STRINGS ${trace} t LIMIT_COUNT 2)
  list(GET t 0 h)
  if(NOT h STREQUAL "iteration,evaluations,best,current,control,elapsed_s")
    message(FATAL_ERROR "${trace}: header ${h}")
  endif()
endforeach()
if(NOT out MATCHES "all objects:" OR NOT out MATCHES "\n  sa +1 " OR NOT out MATCHES "\n  ceres +1 ")
  message(FATAL_ERROR "no table of medians:\n${out}")
endif()
# --resume keeps the two rows and runs only the missing optimiser; the kept rows are unchanged.
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects mug_round --optimizers sa,ceres,multistart-ceres --repetitions 1 --selection per-type
                        --seed 3 --seeds-per-type 40 --query-kernels 300 --steps 60 --no-disturbances --resume
                        --out ${OUT}/bench
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err MATCHES "--resume: 2 runs kept")
  message(FATAL_ERROR "bench --resume failed (${rc}):\n${out}\n${err}")
endif()
if(err MATCHES "seed 3 sa:" OR err MATCHES "seed 3 ceres:" OR NOT err MATCHES "seed 3 multistart-ceres:")
  message(FATAL_ERROR "--resume reran a kept run or skipped the missing one:\n${err}")
endif()
file(STRINGS ${OUT}/bench/summary.csv resumed)
list(LENGTH resumed n)
list(GET resumed 1 sa2)
list(GET resumed 2 ceres2)
if(NOT n EQUAL 4 OR NOT sa2 STREQUAL sa OR NOT ceres2 STREQUAL ceres)
  message(FATAL_ERROR "summary after --resume (${n} lines):\n${resumed}")
endif()
list(GET resumed 3 ms)
if(NOT ms MATCHES "^multistart-ceres,mug_round,3,")
  message(FATAL_ERROR "multistart-ceres row: ${ms}")
endif()
# every row records the trials' pad friction (the defaults here); --resume with other pads is refused
if(NOT ms MATCHES ",0.003,0.003,per-type$")
  message(FATAL_ERROR "multistart-ceres row lacks the default pad friction and selection: ${ms}")
endif()
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects mug_round --optimizers sa --repetitions 1 --selection per-type
                        --seed 3 --seeds-per-type 40 --query-kernels 300 --steps 60 --no-disturbances --resume
                        --pad-rolling 0 --pad-spinning 0 --out ${OUT}/bench
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "bench/summary.csv" OR NOT err MATCHES "pad friction 0.003/0.003 m, this run's is 0/0")
  message(FATAL_ERROR "--resume with other pads: exit ${rc}, ${err}")
endif()
# A kept row of another budget: one line naming the file and the values, exit 1, file untouched.
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects mug_round --optimizers sa --repetitions 1 --selection per-type --seed 3
                        --seeds-per-type 40 --query-kernels 300 --steps 60 --no-disturbances --budget 999 --resume
                        --out ${OUT}/bench
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(STRIP "${err}" err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "summary.csv" OR NOT err MATCHES "this run's is 999" OR err MATCHES "\n")
  message(FATAL_ERROR "--resume with another budget: exit ${rc}, ${err}")
endif()
file(STRINGS ${OUT}/bench/summary.csv after)
if(NOT after STREQUAL resumed)
  message(FATAL_ERROR "--resume with another budget changed summary.csv")
endif()
# --selection across-types: the paper's search (one population of every type); its row says so
# and its trace is the one search's (rows, not empty); --resume of per-type rows with it is
# refused; an unknown value is a usage error (exit 2, nothing written).
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects mug_round --optimizers sa --repetitions 1 --seed 3
                        --seeds-per-type 40 --query-kernels 300 --steps 60 --no-disturbances --selection across-types
                        --out ${OUT}/bench-x
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(STRINGS ${OUT}/bench-x/summary.csv xlines)
list(LENGTH xlines n)
if(NOT rc EQUAL 0 OR NOT n EQUAL 2)
  message(FATAL_ERROR "bench --selection across-types failed (${rc}, ${n} lines):\n${out}\n${err}")
endif()
list(GET xlines 1 xrow)
if(NOT xrow MATCHES "^sa,mug_round,3,[0-9]+,[0-9.]+,-?[0-9.e+-]+,[01],[01],[0-9]+,.*,across-types$")
  message(FATAL_ERROR "across-types row: ${xrow}")
endif()
file(STRINGS ${OUT}/bench-x/traces/sa__mug_round__seed3.csv xtrace)
list(LENGTH xtrace n)
if(n LESS 3)
  message(FATAL_ERROR "across-types trace has ${n} lines: ${xtrace}")
endif()
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects mug_round --optimizers sa --repetitions 1 --seed 3
                        --seeds-per-type 40 --query-kernels 300 --steps 60 --no-disturbances --selection across-types
                        --resume --out ${OUT}/bench
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "bench/summary.csv" OR NOT err MATCHES "has selection per-type, this run's is across-types")
  message(FATAL_ERROR "--resume with another selection: exit ${rc}, ${err}")
endif()
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects mug_round --selection both --out ${OUT}/bad-selection
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--selection: unknown value 'both'" OR EXISTS ${OUT}/bad-selection)
  message(FATAL_ERROR "--selection both: exit ${rc}, ${err}")
endif()
# A summary written before the selection column existed is read as per-type (all were):
# --resume keeps its three rows and runs nothing (the file stays as it was: nothing new to write).
file(READ ${OUT}/bench/summary.csv current)
string(REPLACE ",selection\n" "\n" old "${current}")
string(REPLACE ",per-type\n" "\n" old "${old}")
file(WRITE ${OUT}/bench-old/summary.csv "${old}")
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects mug_round --optimizers sa,ceres,multistart-ceres --repetitions 1 --selection per-type
                        --seed 3 --seeds-per-type 40 --query-kernels 300 --steps 60 --no-disturbances --resume
                        --out ${OUT}/bench-old
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err MATCHES "--resume: 3 runs kept" OR err MATCHES "evaluations,")
  message(FATAL_ERROR "--resume of a summary without the selection column: exit ${rc}, ${err}")
endif()
if(old MATCHES "per-type" OR NOT current MATCHES "per-type")
  message(FATAL_ERROR "the old-format summary was not made: ${old}")
endif()
# A malformed summary: one line naming the file and the value, exit 1.
file(WRITE ${OUT}/broken/summary.csv "optimizer,object,seed,evaluations,wall_s,best_nll,success_lift,success_strict,evals_to_sa_final,objective_best,gradient_evaluations,budget,infer_s,trial_s,grasp_type,displacement_m,rotation_deg,reason,pad_rolling_m,pad_spinning_m\nsa,mug_round,3,12x,1,,,,,1,0,0,0,,,,,,0.003,0.002\n")
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects mug_round --optimizers sa --repetitions 1 --selection per-type --seed 3
                        --seeds-per-type 40 --query-kernels 300 --steps 60 --no-trials --resume --out ${OUT}/broken
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "broken/summary.csv" OR NOT err MATCHES "evaluations = '12x'")
  message(FATAL_ERROR "--resume on a malformed summary: exit ${rc}, ${err}")
endif()
# basin infer --collision-cloud: the sensed cloud itself gives the same plan as without it,
# bit for bit; a missing collision cloud is one line naming the file, exit 1, nothing written.
execute_process(COMMAND ${EXE} sense --object mug_round --out ${OUT}/mug.pcd RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "basin sense failed (${rc})")
endif()
set(tiny --seeds-per-type 40 --query-kernels 300 --steps 60 --quiet)
execute_process(COMMAND ${EXE} infer --models ${OUT}/models --cloud ${OUT}/mug.pcd ${tiny} --out ${OUT}/plain.json
                RESULT_VARIABLE rc1 OUTPUT_QUIET ERROR_VARIABLE e1)
execute_process(COMMAND ${EXE} infer --models ${OUT}/models --cloud ${OUT}/mug.pcd --collision-cloud ${OUT}/mug.pcd ${tiny}
                        --out ${OUT}/same.json
                RESULT_VARIABLE rc2 OUTPUT_QUIET ERROR_VARIABLE e2)
if(NOT rc1 EQUAL 0 OR NOT rc2 EQUAL 0)
  message(FATAL_ERROR "basin infer failed (${rc1}, ${rc2}):\n${e1}\n${e2}")
endif()
file(READ ${OUT}/plain.json plain)
file(READ ${OUT}/same.json same)
if(NOT plain STREQUAL same)
  message(FATAL_ERROR "--collision-cloud = --cloud changed the grasp plan")
endif()
execute_process(COMMAND ${EXE} infer --models ${OUT}/models --cloud ${OUT}/mug.pcd --collision-cloud ${OUT}/nosuch.pcd ${tiny}
                        --out ${OUT}/missing.json
                RESULT_VARIABLE rc ERROR_VARIABLE err)
string(STRIP "${err}" err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "nosuch.pcd" OR err MATCHES "\n" OR EXISTS ${OUT}/missing.json)
  message(FATAL_ERROR "--collision-cloud missing file: exit ${rc}, ${err}")
endif()
# basin infer --verify K: the plan holds the same grasps, the verified one first and the
# others in their order (the same top-4 plan as plain.json, --top 4 here).
execute_process(COMMAND ${EXE} infer --models ${OUT}/models --cloud ${OUT}/mug.pcd ${tiny} --top 4 --out ${OUT}/top4.json
                RESULT_VARIABLE rc1 OUTPUT_QUIET ERROR_VARIABLE e1)
execute_process(COMMAND ${EXE} infer --models ${OUT}/models --cloud ${OUT}/mug.pcd ${tiny} --top 4 --verify 3
                        --out ${OUT}/verified.json
                RESULT_VARIABLE rc2 OUTPUT_VARIABLE out ERROR_VARIABLE e2)
if(NOT rc1 EQUAL 0 OR NOT rc2 EQUAL 0)
  message(FATAL_ERROR "basin infer --verify failed (${rc1}, ${rc2}):\n${e1}\n${e2}")
endif()
file(READ ${OUT}/top4.json top4)
file(READ ${OUT}/verified.json verified)
if(out MATCHES "verified: rank ([0-2]) lifted the proxy body \\(([1-3]) tried\\)")
  set(r ${CMAKE_MATCH_1})
  math(EXPR expect_tried "${r} + 1")
  if(NOT CMAKE_MATCH_2 EQUAL expect_tried)
    message(FATAL_ERROR "--verify stopped after ${CMAKE_MATCH_2} trials, not at rank ${r}:\n${out}")
  endif()
elseif(out MATCHES "verified: none of the first [1-3] lifted the proxy body")
  set(r 0)
else()
  message(FATAL_ERROR "basin infer --verify printed no verification line:\n${out}")
endif()
string(JSON n LENGTH "${top4}" grasps)
string(JSON n_verified LENGTH "${verified}" grasps)
if(NOT n EQUAL n_verified OR n LESS 1)
  message(FATAL_ERROR "--verify: the plan holds ${n_verified} grasps, the plain one ${n}")
endif()
math(EXPR last "${n} - 1")
set(order ${r})
foreach(i RANGE ${last})
  if(NOT i EQUAL r)
    list(APPEND order ${i})
  endif()
endforeach()
set(k 0)
foreach(i ${order})
  string(JSON want GET "${top4}" grasps ${i} likelihood)
  string(JSON got GET "${verified}" grasps ${k} likelihood)
  if(NOT want STREQUAL got)
    message(FATAL_ERROR "--verify: grasp ${k} of the plan is not ranked grasp ${i} (${got} vs ${want}; order ${order})")
  endif()
  math(EXPR k "${k} + 1")
endforeach()
# Usage errors: exit 2, a one-line message naming the value, no output folder.
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects mug_round --optimizers sa,nosuch --out ${OUT}/bad
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "unknown optimizer 'nosuch'" OR EXISTS ${OUT}/bad)
  message(FATAL_ERROR "unknown optimizer: exit ${rc}, ${err}")
endif()
string(STRIP "${err}" err)
if(err MATCHES "\n")
  message(FATAL_ERROR "the error is not one line: ${err}")
endif()
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects no_such_object --out ${OUT}/bad
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "no_such_object")
  message(FATAL_ERROR "unknown object: exit ${rc}, ${err}")
endif()
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects mug_round --repetitions 0 --out ${OUT}/bad
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--repetitions")
  message(FATAL_ERROR "--repetitions 0: exit ${rc}, ${err}")
endif()
execute_process(COMMAND ${EXE} bench --models ${OUT}/models --objects mug_round RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--out")
  message(FATAL_ERROR "no --out: exit ${rc}, ${err}")
endif()
execute_process(COMMAND ${EXE} bench --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "Examples:" OR NOT out MATCHES "multistart-ceres")
  message(FATAL_ERROR "bench --help: exit ${rc}\n${out}")
endif()

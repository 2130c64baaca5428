include(${CMAKE_CURRENT_LIST_DIR}/csv_rows.cmake)
# basin reproduce ARGN, which must succeed (WHAT names it in the failure).
function(reproduce_ok what)
  execute_process(COMMAND ${EXE} reproduce ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "basin reproduce ${what} failed (${rc}):\n${out}\n${err}")
  endif()
endfunction()
# DIR/summary.json must match REGEX (it records WHAT).
function(expect_summary dir regex what)
  file(READ ${dir}/summary.json summary)
  if(NOT summary MATCHES "${regex}")
    message(FATAL_ERROR "${dir}/summary.json does not record ${what}:\n${summary}")
  endif()
endfunction()
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
# Without --out the run writes to results/reproduce under the working directory (never into
# the shipped paper/results).
set(RUN ${OUT}/results/reproduce)
execute_process(COMMAND ${EXE} reproduce --objects jug --seeds-per-type 300 --plans-out ${OUT}/plans
                WORKING_DIRECTORY ${OUT} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "basin reproduce failed (${rc}):\n${out}\n${err}")
endif()
string(STRIP "${out}" out)
string(REGEX MATCH "[^\n]*$" last "${out}")
if(NOT last MATCHES "^success: lift [0-9]+/1 \\([0-9]+%\\), strict [0-9]+/1 \\([0-9]+%\\) under the randomised judge  \\(paper: 12/15 \\(80%\\)\\)$")
  message(FATAL_ERROR "last line is not the success line: '${last}'")
endif()
foreach(f reproduce.csv summary.json scenes/jug__p0.json)
  if(NOT EXISTS ${RUN}/${f})
    message(FATAL_ERROR "missing ${RUN}/${f}")
  endif()
endforeach()
# --replay: the kept plan executed again gives the same trial, column for column (but the
# two wall times, and infer_s is 0); another seed (exit 2, bad input), a broken record and a
# missing plan (exit 1, file errors) and the ablations are refused, with nothing written.
if(NOT EXISTS ${OUT}/plans/jug__p0.json)
  message(FATAL_ERROR "--plans-out did not keep ${OUT}/plans/jug__p0.json")
endif()
execute_process(COMMAND ${EXE} reproduce --objects jug --replay ${OUT}/plans --no-scenes --out ${OUT}/replay
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "basin reproduce --replay failed (${rc}):\n${out}\n${err}")
endif()
file(STRINGS ${RUN}/reproduce.csv first)
file(STRINGS ${OUT}/replay/reproduce.csv second)
list(GET first 0 header)
list(GET first 1 a)
list(GET second 1 b)
# every column but the wall times (a replay verifies nothing), the judge's included: a replay
# draws the same judge
csv_drop(a "${a}" "${header}" ${csv_timings})
csv_drop(b "${b}" "${header}" ${csv_timings})
if(NOT a STREQUAL b)
  message(FATAL_ERROR "the replayed trial differs:\n${a}\n${b}")
endif()
expect_summary(${OUT}/replay "\"replay\": \"[^\"]*plans\"" "the replay")
# The randomised judge (on by default) is recorded with its ranges; --no-judge leaves the nominal
# trial as it is, the judged columns empty, the summary's judge null and the headline nominal.
expect_summary(${RUN} "\"judge\": {\n *\"com_offset_m\": 0.005,\n *\"friction\": \\[\n *0.5,\n *1.0\n *\\]" "the judge's ranges")
execute_process(COMMAND ${EXE} reproduce --objects jug --replay ${OUT}/plans --no-scenes --no-judge --out ${OUT}/replay_nojudge
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(STRIP "${out}" out)
string(REGEX MATCH "[^\n]*$" last "${out}")
if(NOT rc EQUAL 0 OR NOT last MATCHES "^success: lift [0-9]+/1 \\([0-9]+%\\), strict [0-9]+/1 \\([0-9]+%\\) under the nominal judge")
  message(FATAL_ERROR "--no-judge: exit ${rc}, last line '${last}'\n${err}")
endif()
expect_summary(${OUT}/replay_nojudge "\"judge\": null" "--no-judge")
file(STRINGS ${OUT}/replay_nojudge/reproduce.csv nojudge_rows)
list(GET nojudge_rows 1 nojudge)
set(judged_columns judged_lift judged_strict judged_held judged_displacement_m judged_rotation_deg judged_reason judge_s
                   judge_draw)
csv_pick(empty "${nojudge}" "${header}" ${judged_columns})
csv_drop(nojudge "${nojudge}" "${header}" ${csv_timings} ${judged_columns})
list(GET second 1 judged)
csv_drop(judged "${judged}" "${header}" ${csv_timings} ${judged_columns})
if(NOT empty STREQUAL "-,-,-,-,-,-,-,-" OR NOT nojudge STREQUAL judged)
  message(FATAL_ERROR "--no-judge changed the nominal trial or left judged columns:\n${judged}\n${nojudge}\n${empty}")
endif()
# A replay under another trial option: the summary records it (the squeeze; 0 by default).
reproduce_ok("--replay --squeeze" --objects jug --replay ${OUT}/plans --no-scenes --squeeze 0.25 --out ${OUT}/replay_squeeze)
expect_summary(${OUT}/replay_squeeze "\"squeeze_s\": 0.25" "the squeeze")
expect_summary(${OUT}/replay "\"squeeze_s\": 0.0" "the default squeeze")
# ... and the walls' box width (the objects' and the proxy's; 0.0075 m by default).
reproduce_ok("--replay --wall-box-width" --objects jug --replay ${OUT}/plans --no-scenes --wall-box-width 0.015
             --out ${OUT}/replay_walls)
expect_summary(${OUT}/replay_walls "\"wall_box_width_m\": 0.015" "the walls' box width")
expect_summary(${OUT}/replay "\"wall_box_width_m\": 0.0075" "the default walls' box width")
# A replay with an error of execution of size 0 is the plain replay, column for column (the
# draw's seed then does nothing); one of 2 mm and 1 deg is recorded in the summary.
execute_process(COMMAND ${EXE} reproduce --objects jug --replay ${OUT}/plans --no-scenes --wrist-error-seed 9
                        --out ${OUT}/replay_error0 RESULT_VARIABLE rc ERROR_VARIABLE err)
file(STRINGS ${OUT}/replay/reproduce.csv plain_rows)
file(STRINGS ${OUT}/replay_error0/reproduce.csv error0_rows)
list(GET plain_rows 1 plain_row)
list(GET error0_rows 1 error0_row)
# the columns up to the reason (sensing, planning and the nominal verdict)
set(upto_reason object placement azimuth_deg shift_x_m shift_y_m coverage cloud_points grasps grasp_type example
                likelihood success_lift success_strict displacement_m rotation_deg reason)
csv_pick(plain_row "${plain_row}" "${header}" ${upto_reason})
csv_pick(error0_row "${error0_row}" "${header}" ${upto_reason})
if(NOT rc EQUAL 0 OR NOT error0_row STREQUAL plain_row)
  message(FATAL_ERROR "a replay with --wrist-error 0 differs from the plain replay (${rc}):\n${plain_row}\n${error0_row}\n${err}")
endif()
reproduce_ok("--replay --wrist-error" --objects jug --replay ${OUT}/plans --no-scenes --wrist-error 0.002
             --wrist-error-deg 1 --wrist-error-seed 2 --out ${OUT}/replay_error)
expect_summary(${OUT}/replay_error "\"wrist_error\": {\n *\"deg\": 1.0,\n *\"m\": 0.002,\n *\"seed\": 2\n *}"
               "the error of execution")
execute_process(COMMAND ${EXE} reproduce --objects jug --replay ${OUT}/plans --seed 2 --out ${OUT}/replay2
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "jug__p0.json: a plan for seed 1, this run's is 2" OR EXISTS ${OUT}/replay2/reproduce.csv)
  message(FATAL_ERROR "--replay with another seed: exit ${rc}, ${err}")
endif()
file(MAKE_DIRECTORY ${OUT}/noplans)
execute_process(COMMAND ${EXE} reproduce --objects jug --replay ${OUT}/noplans --out ${OUT}/replay3
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "noplans/jug__p0.json" OR EXISTS ${OUT}/replay3/reproduce.csv)
  message(FATAL_ERROR "--replay without the plan: exit ${rc}, ${err}")
endif()
file(MAKE_DIRECTORY ${OUT}/brokenplans)
file(WRITE ${OUT}/brokenplans/jug__p0.json "{\"format_version\": 1, \"object\": \"jug\"}")
execute_process(COMMAND ${EXE} reproduce --objects jug --replay ${OUT}/brokenplans --out ${OUT}/replay4
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "brokenplans/jug__p0.json: missing field 'placement'" OR EXISTS ${OUT}/replay4/reproduce.csv)
  message(FATAL_ERROR "--replay of a broken record: exit ${rc}, ${err}")
endif()
execute_process(COMMAND ${EXE} reproduce --objects jug --replay ${OUT}/plans --plans-out ${OUT}/plans2 --out ${OUT}/replay6
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--replay and --plans-out" OR EXISTS ${OUT}/replay6/reproduce.csv)
  message(FATAL_ERROR "--replay with --plans-out: exit ${rc}, ${err}")
endif()
execute_process(COMMAND ${EXE} reproduce --objects jug --replay ${OUT}/plans --ablations --out ${OUT}/replay5
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--replay" OR EXISTS ${OUT}/replay5/reproduce.csv)
  message(FATAL_ERROR "--replay with --ablations: exit ${rc}, ${err}")
endif()
execute_process(COMMAND ${EXE} reproduce --objects no_such_object --out ${OUT}/bad RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "no_such_object" OR EXISTS ${OUT}/bad/reproduce.csv)
  message(FATAL_ERROR "unknown object: exit ${rc}, ${err}")
endif()
# Another optimiser through the same strategy: the summary records it.
reproduce_ok("--optimizer ceres" --objects jug --seeds-per-type 100 --optimizer ceres --motor recorded --no-scenes --verify 0
             --sigma-position 0.008 --cutoff 4 --out ${OUT}/ceres)
expect_summary(${OUT}/ceres "\"optimizer\": \"ceres\"" "the optimiser")
expect_summary(${OUT}/ceres "\"motor\": \"recorded\"" "the motor profile")
expect_summary(${OUT}/ceres "\"contact_sigma_position_m\": 0.008" "sigma_p")
expect_summary(${OUT}/ceres "\"query_cutoff_sigmas\": 4.0" "the cut-off")
expect_summary(${RUN} "\"motor\": \"after-arrival\"" "the default motor profile")
execute_process(COMMAND ${EXE} reproduce --objects jug --motor late --out ${OUT}/badmotor RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--motor: unknown motor profile 'late'" OR EXISTS ${OUT}/badmotor/reproduce.csv)
  message(FATAL_ERROR "unknown motor profile: exit ${rc}, ${err}")
endif()
execute_process(COMMAND ${EXE} reproduce --objects jug --optimizer simplex --out ${OUT}/badopt RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "simplex" OR EXISTS ${OUT}/badopt/reproduce.csv)
  message(FATAL_ERROR "unknown optimiser: exit ${rc}, ${err}")
endif()
# --types: one grasp type searched alone; every trial's grasp is of that type, and the summary says so.
reproduce_ok("--types pinch" --objects jug --seeds-per-type 100 --types pinch --no-scenes --verify 0 --out ${OUT}/pinch)
file(STRINGS ${OUT}/pinch/reproduce.csv rows)
list(GET rows 1 row)
if(NOT row MATCHES "^jug,0,[^,]*,[^,]*,[^,]*,[^,]*,[^,]*,[^,]*,pinch,")
  message(FATAL_ERROR "--types pinch: the trial's grasp is not a pinch grasp:\n${row}")
endif()
expect_summary(${OUT}/pinch "\"types\": \\[\n *\"pinch\"\n *\\]" "--types")
expect_summary(${RUN} "\"types\": \"all\"" "that every type was searched")
execute_process(COMMAND ${EXE} reproduce --objects jug --types grip --out ${OUT}/badtype RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--types: the models learned from .* have no grasp type 'grip' \\(they have rim, pinch, handle\\)"
   OR EXISTS ${OUT}/badtype/reproduce.csv)
  message(FATAL_ERROR "unknown grasp type: exit ${rc}, ${err}")
endif()
# --verify K (with --refine 0, the verification alone): the verification step's columns (rank < proxy_tried <= K, proxy_lifted 0 or 1,
# the 22nd to 24th) and the summary's verify_top; a replay of its kept plans runs no
# verification but reports the kept plan's rank and proxy columns, column for column.
reproduce_ok("--verify 2" --objects jug --seeds-per-type 100 --verify 2 --refine 0 --no-scenes --plans-out ${OUT}/verify_plans
             --out ${OUT}/verify)
expect_summary(${OUT}/verify "\"verify_top\": 2" "--verify")
expect_summary(${RUN} "\"verify_top\": 5" "the default verification (basin's method; 0 is the paper's)")
file(STRINGS ${OUT}/verify/reproduce.csv rows)
list(GET rows 1 row)
csv_pick(choice "${row}" "${header}" rank proxy_tried proxy_lifted verify_s refined refine_tried)
if(NOT choice MATCHES "^(0,1,[01]|0,2,[01]|1,2,1),[0-9.e+-]+,0,0$")
  message(FATAL_ERROR "--verify 2: the rank, proxy_tried and proxy_lifted columns are not a verification's:\n${row}")
endif()
# --refine M (on by default, M = 0.02 with 2 errors): the last two columns are the variant
# executed (0-6) and the proxy trials the refinement ran (1-7 without errors); the summary
# records both and the errors' size, and with --refine 0 both columns are 0 (checked on the
# --verify 2 row above).
reproduce_ok("--refine" --objects jug --seeds-per-type 100 --verify 2 --refine 0.01 --refine-errors 0 --verify-error 0.004
             --no-scenes --out ${OUT}/refine)
expect_summary(${OUT}/refine "\"refine\": {\n *\"errors\": 0,\n *\"m\": 0.01\n *}" "--refine")
expect_summary(${OUT}/refine "\"refine_error\": {\n *\"deg\": 2.0,\n *\"m\": 0.004\n *}" "--verify-error 0.004")
expect_summary(${RUN} "\"refine_error\": {\n *\"deg\": 2.0,\n *\"m\": 0.003\n *}" "the default refinement errors' size")
expect_summary(${OUT}/verify "\"refine\": {\n *\"errors\": 2,\n *\"m\": 0.0\n *}" "--refine 0 (off)")
expect_summary(${RUN} "\"refine\": {\n *\"errors\": 2,\n *\"m\": 0.02\n *}" "the default refinement")
file(STRINGS ${OUT}/refine/reproduce.csv rrows)
list(GET rrows 1 rrow)
csv_pick(rrefine "${rrow}" "${header}" refined refine_tried)
if(NOT rrefine MATCHES "^([0-6]),([1-7])$" OR CMAKE_MATCH_1 GREATER_EQUAL CMAKE_MATCH_2)
  message(FATAL_ERROR "--refine: the refined and refine_tried columns are not a refinement's:\n${rrow}")
endif()
# The experiments measured and not adopted (docs/history.md) are not in the summary.
file(READ ${RUN}/summary.json run_summary)
foreach(key reach_alpha_per_m verify_errors proxy_mass proxy_light proxy_handle_depth proxy_wall_chord_m verify_per_type
            refine_turn_deg refine_margin)
  if(run_summary MATCHES "\"${key}\"")
    message(FATAL_ERROR "${RUN}/summary.json still records the removed experiment ${key}")
  endif()
endforeach()
# --audit K: OUT/audit.csv holds the first K ranked grasps, one row each, the executed one
# marked (the verification's choice), and the summary records K; the verdict columns are the
# --verify 2 run's (the audit changes no verdict).
reproduce_ok("--audit 2" --objects jug --seeds-per-type 100 --verify 2 --audit 2 --refine 0 --no-scenes
             --plans-out ${OUT}/audit_plans --out ${OUT}/audit)  # plans kept as in the --verify 2 run: the same bits executed
expect_summary(${OUT}/audit "\"audit_top\": 2" "--audit")
expect_summary(${OUT}/verify "\"audit_top\": 0" "no audit by default")
file(STRINGS ${OUT}/audit/audit.csv arows)
list(LENGTH arows n)
list(GET arows 0 aheader)
if(NOT n EQUAL 3 OR NOT aheader MATCHES "^object,placement,rank,executed,grasp_type,")
  message(FATAL_ERROR "--audit 2: audit.csv is not a header and two candidates:\n${arows}")
endif()
list(GET arows 1 a0)
list(GET arows 2 a1)
if(NOT a0 MATCHES "^jug,0,0,[01]," OR NOT a1 MATCHES "^jug,0,1,[01],")
  message(FATAL_ERROR "--audit 2: audit.csv's rows are not jug's ranks 0 and 1:\n${a0}\n${a1}")
endif()
file(STRINGS ${OUT}/audit/reproduce.csv audited)
list(GET audited 1 audited)
file(STRINGS ${OUT}/verify/reproduce.csv plain_rows)
list(GET plain_rows 1 plain_row)
foreach(v audited plain_row)  # drop the wall times
  csv_drop(${v} "${${v}}" "${header}" ${csv_timings})
endforeach()
if(NOT audited STREQUAL plain_row)
  message(FATAL_ERROR "--audit changed the trial's record:\n${plain_row}\n${audited}")
endif()
reproduce_ok("--replay of verified plans" --objects jug --replay ${OUT}/verify_plans --no-scenes --out ${OUT}/verify_replay)
file(STRINGS ${OUT}/verify_replay/reproduce.csv rows)
list(GET rows 1 replayed)
# every column but the wall times
foreach(v row replayed)
  csv_drop(${v} "${${v}}" "${header}" ${csv_timings})
endforeach()
if(NOT row STREQUAL replayed)
  message(FATAL_ERROR "the replay of a verified plan differs:\n${row}\n${replayed}")
endif()
execute_process(COMMAND ${EXE} reproduce --objects jug --verify -1 --out ${OUT}/badverify RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "--verify must be >= 0, got -1" OR EXISTS ${OUT}/badverify/reproduce.csv)
  message(FATAL_ERROR "--verify -1: exit ${rc}, ${err}")
endif()
# --ablations: the five variants beside the full method on the same placements, each under
# both judges, the paper's own method (the best grasp, recorded motor, no verification or
# refinement) among them; summary.json counts each.
reproduce_ok("--ablations" --objects jug --seeds-per-type 100 --verify 2 --ablations --no-scenes --out ${OUT}/ablations)
file(STRINGS ${OUT}/ablations/ablations.csv ab)
list(LENGTH ab n)
list(GET ab 0 abheader)
if(NOT n EQUAL 7 OR NOT abheader STREQUAL
   "variant,lift_successes,strict_successes,trials,lift_rate,lift_low,lift_high,strict_rate,judged_lift_successes,judged_strict_successes")
  message(FATAL_ERROR "--ablations: ablations.csv is not a header and six rows:\n${ab}")
endif()
foreach(v full single_trajectory single_example no_collision_expert random_grasp paper_method)
  string(REGEX MATCH "(^|;)${v},[0-1],[0-1],1,[^;]*,[0-1],[0-1](;|$)" row "${ab}")
  if(NOT row)
    message(FATAL_ERROR "--ablations: no row for ${v} with both judges' counts:\n${ab}")
  endif()
  if(NOT v STREQUAL "full" AND NOT EXISTS ${OUT}/ablations/ablation_${v}.csv)
    message(FATAL_ERROR "--ablations: missing ablation_${v}.csv")
  endif()
endforeach()
expect_summary(${OUT}/ablations "\"paper_method\": {\n *\"judged_lift\": [0-1],\n *\"judged_strict\": [0-1],\n *\"lift\": [0-1]"
               "the paper's method among the ablations")

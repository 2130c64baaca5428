# proxy_factorial on the plan eval.cli_reproduce_small kept (its fixture): one row per body, the
# object's row repeating the reproduce trial's lift verdict and hold rotation (the same
# simulation up to the hold's end), --bodies picking rows, and the refusals (another seed, a
# missing folder, an unknown body: exit 1, one line naming the file or value, no CSV).
# cmake -DEXE=proxy_factorial -DRUN=reproduce-small-dir -DOUT=dir -P proxy_factorial.cmake
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${EXE} --plans ${RUN}/plans --seed 1 --out ${OUT}/factorial.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "proxy_factorial failed (${rc}):\n${out}\n${err}")
endif()
file(STRINGS ${OUT}/factorial.csv rows)
list(GET rows 0 header)
list(LENGTH rows n)
if(NOT n EQUAL 16)
  message(FATAL_ERROR "expected a header and 15 bodies, got ${n} lines:\n${rows}")
endif()
set(bodies "")
foreach(row ${rows})
  string(REPLACE "," ";" f "${row}")
  list(GET f 4 body)
  list(APPEND bodies ${body})
  if(body STREQUAL "O")
    list(GET f 6 lift)
    list(GET f 11 rot)
  endif()
endforeach()
if(NOT bodies STREQUAL "body;O;P;Pc;F;Fc;FOd;FhOd;FcOd;FchOd;Ox05;Oy05;Ox2;Oy2;Of25;Of50")
  message(FATAL_ERROR "bodies: ${bodies}")
endif()
file(STRINGS ${RUN}/results/reproduce/reproduce.csv trials)  # the run wrote to its default folder
list(GET trials 1 trial)
string(REPLACE "," ";" t "${trial}")
list(GET t 11 want_lift)
list(GET t 14 want_rot)
if(NOT lift STREQUAL want_lift)
  message(FATAL_ERROR "the object's lift ${lift}, the reproduce trial's ${want_lift}")
endif()
if(NOT rot STREQUAL want_rot)
  message(FATAL_ERROR "the object's hold rotation ${rot}, the reproduce trial's ${want_rot}")
endif()
# --bodies: only those, each row equal to the full run's
execute_process(COMMAND ${EXE} --plans ${RUN}/plans --seed 1 --bodies Of50,O --out ${OUT}/some.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(STRINGS ${OUT}/some.csv some)
list(GET rows 1 row_o)
list(GET rows 15 row_of50)
if(NOT rc EQUAL 0 OR NOT some STREQUAL "${header};${row_o};${row_of50}")
  message(FATAL_ERROR "--bodies Of50,O (${rc}): ${some}\n${err}")
endif()
foreach(bad "--plans;${RUN}/plans;--seed;2" "--plans;${OUT}/none;--seed;1" "--plans;${RUN}/plans;--seed;1;--bodies;O,Q")
  execute_process(COMMAND ${EXE} ${bad} --out ${OUT}/bad.csv RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX REPLACE "[*][*] WARNING [*][*][^\n]*\n" "" err "${err}")  # PCL's io notices
  string(STRIP "${err}" err)
  if(NOT rc EQUAL 1 OR NOT err MATCHES "^proxy_factorial: [^\n]*(plans/jug__p0.json: seed 1, not --seed 2|none: not a folder|--bodies: unknown body 'Q')$"
     OR EXISTS ${OUT}/bad.csv)
    message(FATAL_ERROR "${bad}: exit ${rc}, stderr '${err}'")
  endif()
endforeach()
# --wall-box-width: the object's walls (and the proxies') rebuilt with rings of coarser boxes (3 cm,
# the earlier default): the object's row has fewer shapes and names the width; a width
# out of range is refused, no CSV.
execute_process(COMMAND ${EXE} --plans ${RUN}/plans --seed 1 --bodies O --wall-box-width 0.03 --out ${OUT}/fine.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(STRINGS ${OUT}/fine.csv fine)
list(LENGTH fine n)
if(NOT rc EQUAL 0 OR NOT n EQUAL 2)
  message(FATAL_ERROR "--wall-box-width 0.015 (${rc}): ${fine}\n${err}")
endif()
list(GET fine 1 row_fine)
string(REPLACE "," ";" f "${row_fine}")
string(REPLACE "," ";" d "${row_o}")
list(GET f 13 shapes_fine)
list(GET d 13 shapes_default)
list(GET f 14 width_fine)
list(GET d 14 width_default)
if(NOT shapes_fine LESS shapes_default OR NOT width_fine STREQUAL "0.03" OR NOT width_default STREQUAL "0.0075")
  message(FATAL_ERROR "shapes ${shapes_default} at ${width_default} m, ${shapes_fine} at ${width_fine} m")
endif()
execute_process(COMMAND ${EXE} --plans ${RUN}/plans --seed 1 --wall-box-width 0.001 --out ${OUT}/bad.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "proxy_factorial: --wall-box-width must be a number in \\[0.005000, 0.100000\\] \\(m\\), got '0.001'"
   OR EXISTS ${OUT}/bad.csv)
  message(FATAL_ERROR "--wall-box-width 0.001: exit ${rc}, stderr '${err}'")
endif()

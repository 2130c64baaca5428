# --config FILE refuses a bad file with one line naming the file and the key, exit 2, and the
# run writes nothing; a value the command checks after parsing names the file and the key too.
# cmake -DEXE=basin -DOUT=dir -P config_errors.cmake
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
# basin ARGN must exit 2 with one line on stderr matching MATCH, and write no OUT/NAME.pcd.
function(expect_refused name match)
  execute_process(COMMAND ${EXE} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(STRIP "${err}" err)
  if(NOT rc EQUAL 2 OR NOT err MATCHES "${match}" OR err MATCHES "\n" OR EXISTS ${OUT}/${name}.pcd)
    message(FATAL_ERROR "${name}: expected exit 2 and one line matching '${match}', got ${rc}:\n${out}\n${err}")
  endif()
endfunction()
# FILE holding TEXT, given to basin sense.
function(refused_file name text match)
  file(WRITE ${OUT}/${name}.toml "${text}")
  expect_refused(${name} "${OUT}/${name}.toml: ${match}" sense --config ${OUT}/${name}.toml --out ${OUT}/${name}.pcd)
endfunction()
refused_file(unknown_key "object = \"jug\"\nbogus = 3\n" "unknown key 'bogus' \\(basin sense has no --bogus")
refused_file(bad_value "object = \"jug\"\nseed = \"abc\"\n" "key 'seed': .*abc")
refused_file(no_equals "object = \"jug\"\nseed 2\n" "unknown key 'seed 2'")
refused_file(section "[sense]\nobject = \"jug\"\n" "sections are not read")
refused_file(twice "object = \"jug\"\nseed = 1\nnoise = 0\nseed = 2\n" "key 'seed' is given twice")
refused_file(config_key "config = \"other.toml\"\n" "unknown key 'config'")
refused_file(help_key "help = true\n" "unknown key 'help'")
refused_file(two_values "object = \"jug\"\nseed = [1, 2]\n" "key 'seed': ")
expect_refused(missing "--config: cannot read the configuration file '${OUT}/nosuch.toml'"
               sense --config ${OUT}/nosuch.toml --object jug --out ${OUT}/missing.pcd)
# A value refused after parsing (a command's own check) names the file and the key; given on
# the command line instead, it is the command line's (no file named).
file(WRITE ${OUT}/rolling.toml "object = \"jug\"\npad-rolling = -1\n")
expect_refused(rolling "--pad-rolling must be finite and >= 0, got -1.000000 \\(${OUT}/rolling.toml, key 'pad-rolling'\\)$"
               execute --config ${OUT}/rolling.toml --grasp ${OUT}/none.json --out ${OUT}/rolling.json)
expect_refused(rolling_flag "--pad-rolling must be finite and >= 0, got -2.000000$"
               execute --config ${OUT}/rolling.toml --grasp ${OUT}/none.json --out ${OUT}/rolling.json --pad-rolling -2)
file(WRITE ${OUT}/selection.toml "selection = \"both\"\n")
expect_refused(selection "--selection: unknown value 'both'.*\\(${OUT}/selection.toml, key 'selection'\\)$"
               reproduce --config ${OUT}/selection.toml --out ${OUT}/selection)
if(EXISTS ${OUT}/selection)
  message(FATAL_ERROR "a refused reproduce wrote ${OUT}/selection")
endif()
# Every subcommand takes --config.
foreach(cmd objects sense features hand demonstrate learn models infer execute evaluate bench reproduce)
  execute_process(COMMAND ${EXE} ${cmd} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "--config TEXT +read options from this TOML file")
    message(FATAL_ERROR "basin ${cmd} --help has no --config:\n${out}")
  endif()
endforeach()

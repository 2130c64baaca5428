basin_add_test(NAME test_learn SOURCES test_contact_model.cpp test_model_io.cpp LIBS basin::learn)
basin_add_test(NAME test_learn_shipped SOURCES test_learn_shipped.cpp LIBS basin::learn)
# The command line: learn the shipped set, show it; a bad folder fails with no output left.
set(out ${CMAKE_CURRENT_BINARY_DIR}/cli-models)
add_test(NAME learn.cli_learn_and_show
  COMMAND ${CMAKE_COMMAND} -E env ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:basin> -DDEMOS=${PROJECT_SOURCE_DIR}/data/demos
          -DOUT=${out} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_learn.cmake)
set_tests_properties(learn.cli_learn_and_show PROPERTIES LABELS cli)

# Tests mirror src/ and optimizers/. Each folder is added once it has a CMakeLists.txt.
foreach(dir core formats density cloud objects hand sim learn infer choice eval optimizers cli paper)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Install basin into a scratch prefix, then configure, build and run a tiny consumer
# project that does find_package(basin) and links basin::core, basin::density and basin::formats,
# and the README's C++ example (tests/consumer/likelihood_example.cpp), run on the shipped data.
add_test(NAME install.consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(install.consumer_find_package PROPERTIES LABELS install TIMEOUT 600)

# The README quotes that example verbatim.
add_test(NAME docs.readme_example
  COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
    -DEXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/likelihood_example.cpp
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/readme_example.cmake)
set_tests_properties(docs.readme_example PROPERTIES LABELS docs)

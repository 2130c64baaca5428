# tests/cloud: mesh and cloud files, the virtual depth camera, surface features, object model.
# test_cloud also links PCL (build tree only) to write PCD files with PCL itself.
basin_add_test(NAME test_cloud
  SOURCES test_mesh_io.cpp test_cloud_io.cpp test_sensor.cpp test_features.cpp test_object_model.cpp
  LIBS basin::cloud basin_pcl
  LABELS cloud)

# `basin features` end to end: a good cloud gives the CSV; bad input exits non-zero and
# leaves no output file.
if(TARGET basin)
  add_test(NAME cli.features
    COMMAND ${CMAKE_COMMAND} -DBASIN=$<TARGET_FILE:basin> -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli-features
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_features.cmake)
  set_tests_properties(cli.features PROPERTIES LABELS "cloud;cli" TIMEOUT 120)
endif()

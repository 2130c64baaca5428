configure_file(version.hpp.in ${PROJECT_BINARY_DIR}/src/basin/core/version.hpp @ONLY)
basin_add_module(NAME core
  SOURCES pose.cpp rng.cpp io.cpp csv.cpp parallel.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS Threads::Threads)
install(FILES ${PROJECT_BINARY_DIR}/src/basin/core/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/basin/core)
set_source_files_properties(io.cpp PROPERTIES COMPILE_DEFINITIONS BASIN_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

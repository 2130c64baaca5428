# basin — learning and inference of dexterous grasps for underactuated hands.
cmake_minimum_required(VERSION 3.22)
# C is enabled because PCL's CMake config (via VTK) needs MPI::MPI_C (see cmake/BasinDependencies.cmake).
project(basin VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Learning and inference of dexterous grasps for underactuated hands")

option(BASIN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BASIN_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(BUILD_SHARED_LIBS "Build basin's modules as shared libraries" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(BASIN_CCACHE ccache)
if(BASIN_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${BASIN_CCACHE}")
  set(CMAKE_C_COMPILER_LAUNCHER "${BASIN_CCACHE}")
endif()

include(GNUInstallDirs)
# Installed binaries and libraries find basin's shared libraries (after GNUInstallDirs, which
# defines CMAKE_INSTALL_LIBDIR; RUNPATH does not serve transitive dependencies otherwise).
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(BasinDependencies)
include(BasinHelpers)

add_subdirectory(src)
add_subdirectory(optimizers)

# benchmarks before tests: a test runs the measurement program benchmarks/ builds (proxy_factorial).
if(BASIN_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(BASIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Exported package config: find_package(basin) in another project.
include(CMakePackageConfigHelpers)
set(BASIN_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/basin")
install(EXPORT basinTargets NAMESPACE basin:: DESTINATION "${BASIN_CMAKE_DIR}")
configure_package_config_file(cmake/basinConfig.cmake.in
  "${PROJECT_BINARY_DIR}/basinConfig.cmake" INSTALL_DESTINATION "${BASIN_CMAKE_DIR}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/basinConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/basinConfig.cmake" "${PROJECT_BINARY_DIR}/basinConfigVersion.cmake"
  DESTINATION "${BASIN_CMAKE_DIR}")
install(DIRECTORY data/ DESTINATION "${CMAKE_INSTALL_DATADIR}/basin")

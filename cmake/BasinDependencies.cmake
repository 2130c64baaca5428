# Every third-party dependency of basin is found here, once, as an imported target.
# The Debian packages that provide them are listed in scripts/install-deps.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)          # Eigen3::Eigen
find_package(Threads REQUIRED)                        # Threads::Threads
find_package(NLopt REQUIRED)                          # NLopt::nlopt
find_package(Ceres REQUIRED)                          # Ceres::ceres
find_package(nlohmann_json 3.10 REQUIRED)             # nlohmann_json::nlohmann_json
find_package(CLI11 REQUIRED)                          # CLI11::CLI11
find_package(urdfdom REQUIRED)                        # urdfdom::urdfdom_model
find_package(fcl REQUIRED)                            # fcl
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)   # PkgConfig::ODE

# PCL's config pulls in VTK, whose VTK::mpi target names MPI::MPI_C: find MPI (C) first,
# or PCL's config fails with "The link interface of target VTK::mpi contains MPI::MPI_C".
find_package(MPI COMPONENTS C QUIET)
find_package(PCL 1.12 REQUIRED COMPONENTS common io kdtree search features filters)
# PCL exports plain variables, not one target: wrap them in an interface target so that
# modules link it like any other dependency and nothing is directory-scoped.
if(NOT TARGET basin_pcl)
  add_library(basin_pcl INTERFACE)
  target_include_directories(basin_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
  target_link_libraries(basin_pcl INTERFACE ${PCL_LIBRARIES})
  target_compile_definitions(basin_pcl INTERFACE ${PCL_DEFINITIONS})
endif()

if(BASIN_BUILD_TESTS)
  find_package(GTest REQUIRED)                        # GTest::gtest, GTest::gtest_main
endif()
if(BASIN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)                    # benchmark::benchmark
endif()

# basin::optimizers — generic optimisers behind one Problem → Result interface. Depends on
# core alone and knows nothing of grasps. Headers are included as <basin/optimizers/...>:
# the build tree exposes this folder under that name through a link in the binary dir.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/include/basin)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/include/basin/optimizers SYMBOLIC)
basin_add_module(NAME optimizers
  SOURCES problem.cpp annealing.cpp nlopt_optimizer.cpp ceres_optimizer.cpp population_search.cpp
  PUBLIC_DEPS basin::core
  PRIVATE_DEPS NLopt::nlopt Ceres::ceres)
target_include_directories(basin_optimizers PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)

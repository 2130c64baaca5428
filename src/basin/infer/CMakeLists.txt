# basin::infer — query densities (Alg. 1), seeds, the reach-to-grasp warp, the grasp
# likelihood cost functor (Eq. 21–24) and its opt::Problem, and the inference pipeline.
# Its result as a grasp plan is basin::formats: inference needs no simulator. Ceres
# (automatic differentiation) and nlohmann (grasp-plan extras) stay private.
basin_add_module(NAME infer
  SOURCES query_density.cpp likelihood.cpp candidates.cpp pipeline.cpp
  PUBLIC_DEPS basin::core basin::density basin::cloud basin::hand basin::learn basin::optimizers basin::formats
  PRIVATE_DEPS Ceres::ceres nlohmann_json::nlohmann_json)

# basin::sim for the synthetic models (synthetic_models.hpp: the teacher's targets and
# training views); inference itself does not link the simulator.
basin_add_test(NAME test_infer
  SOURCES test_query_density.cpp test_likelihood.cpp test_pipeline.cpp
  LIBS basin::infer basin::sim Ceres::ceres)
basin_add_test(NAME test_search SOURCES test_search.cpp LIBS basin::infer basin::optimizers)

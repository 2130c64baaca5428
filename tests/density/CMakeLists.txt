# Ceres is linked here only (ceres::Jet for the autodiff test); the density module does not
# depend on it.
basin_add_test(NAME test_density
  SOURCES test_kernels.cpp test_kde.cpp test_autodiff.cpp test_samplers.cpp
  LIBS basin::density Ceres::ceres)

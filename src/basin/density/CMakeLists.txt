basin_add_module(NAME density
  SOURCES kernels.cpp kde.cpp kde_eval.cpp samplers.cpp
  PUBLIC_DEPS basin::core)

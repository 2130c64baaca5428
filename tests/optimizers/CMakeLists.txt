basin_add_test(NAME test_optimizers SOURCES test_optimizers.cpp LIBS basin::optimizers)

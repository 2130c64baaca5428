basin_add_test(NAME test_choice SOURCES test_choice.cpp LIBS basin::choice basin::learn)

basin_add_test(NAME test_learn SOURCES test_contact_model.cpp LIBS basin::learn)

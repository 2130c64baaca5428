basin_add_test(NAME test_learn SOURCES test_contact_model.cpp test_model_io.cpp LIBS basin::learn)

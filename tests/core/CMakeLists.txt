basin_add_test(NAME test_core SOURCES test_pose.cpp test_rng.cpp test_log_math.cpp test_io.cpp test_csv.cpp test_parallel.cpp LIBS basin::core)

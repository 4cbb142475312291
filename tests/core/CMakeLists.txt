fdem_test(test_core SOURCES test_params.cpp test_h5_file.cpp LIBS fdem_core)

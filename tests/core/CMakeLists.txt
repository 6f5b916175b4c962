domo_add_test(NAME core LABEL core
  SOURCES se3_test.cpp decaying_histogram_test.cpp random_test.cpp data_path_test.cpp clock_test.cpp
  LIBS domo::core)

domo_add_test(NAME core LABEL core
  SOURCES se3_test.cpp decaying_histogram_test.cpp decaying_histogram_load_test.cpp random_test.cpp data_path_test.cpp
    clock_test.cpp
  LIBS domo::core)
# the directory of the object that holds libdomo_core's code: the shared library, or this test
# program when the layers are static (data_path_test.cpp)
target_compile_definitions(domo_test_core PRIVATE
  DOMO_CORE_LIBRARY_DIR="$<IF:$<STREQUAL:$<TARGET_PROPERTY:domo_core,TYPE>,SHARED_LIBRARY>,$<TARGET_FILE_DIR:domo_core>,$<TARGET_FILE_DIR:domo_test_core>>")

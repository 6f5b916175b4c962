# Shared test support (allocation counter), then one folder per layer; each owns its
# CMakeLists.txt and calls domo_add_test().
add_library(domo_test_support STATIC support/allocation_counter.cpp)
target_include_directories(domo_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
foreach(layer IN LISTS DOMO_LAYERS ITEMS install docs examples faults)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

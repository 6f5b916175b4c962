# Installs libdomo into a temporary prefix, moves it, builds examples/consumer against it with
# find_package(domo) and runs it without access to the source tree's data (run_consumer.cmake).
add_test(NAME install.consumer
  COMMAND ${CMAKE_COMMAND}
    -DDOMO_BINARY_DIR=${CMAKE_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${PROJECT_SOURCE_DIR}/examples/consumer
    -DWORK_DIR=${CMAKE_BINARY_DIR}/install-test
    -DGENERATOR=${CMAKE_GENERATOR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install.consumer PROPERTIES LABELS "install" TIMEOUT 600)

# docs/equations.md names, for every thesis equation, the files and tests that implement and check
# it; this keeps those names true as the code moves.
add_test(NAME docs.equations
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_equations.cmake)
set_tests_properties(docs.equations PROPERTIES LABELS "docs")

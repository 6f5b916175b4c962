# The CTest test `format` (label format): clang-format --dry-run -Werror, with the style of the
# top-level .clang-format, over every *.hpp and *.cpp under include/, src/, tests/, examples/, fuzz/, tools/ and
# benchmarks/. The files are found when the test runs (cmake/DomoCheckFormat.cmake), so new files
# are checked without reconfiguring. On by default (-DDOMO_CHECK_FORMAT=OFF leaves it out).
option(DOMO_CHECK_FORMAT "Register the CTest test 'format' (clang-format over the tree)" ON)
if(DOMO_CHECK_FORMAT AND DOMO_BUILD_TESTS)
  find_program(DOMO_CLANG_FORMAT NAMES clang-format clang-format-14)
  if(NOT DOMO_CLANG_FORMAT)
    message(FATAL_ERROR "DOMO_CHECK_FORMAT is ON but clang-format was not found (tools/install-deps.sh installs it)")
  endif()
  add_test(NAME format
    COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${DOMO_CLANG_FORMAT} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -P ${PROJECT_SOURCE_DIR}/cmake/DomoCheckFormat.cmake)
  set_tests_properties(format PROPERTIES LABELS format TIMEOUT 600)
endif()

# Run by the CTest test `format` (cmake/DomoFormat.cmake):
#   cmake -DCLANG_FORMAT=<clang-format> -DSOURCE_DIR=<the source tree> -P DomoCheckFormat.cmake
# Fails, listing each place, when a file under include/ src/ tests/ examples/ benchmarks/ fuzz/ tools/ is not
# formatted as .clang-format says. To fix: clang-format -i <file>.
if(NOT CLANG_FORMAT OR NOT SOURCE_DIR)
  message(FATAL_ERROR "usage: cmake -DCLANG_FORMAT=<program> -DSOURCE_DIR=<dir> -P DomoCheckFormat.cmake")
endif()
set(files "")
foreach(dir include src tests examples benchmarks fuzz tools)
  file(GLOB_RECURSE found LIST_DIRECTORIES false "${SOURCE_DIR}/${dir}/*.hpp" "${SOURCE_DIR}/${dir}/*.cpp")
  list(APPEND files ${found})
endforeach()
list(SORT files)
list(LENGTH files count)
if(count EQUAL 0)
  message(FATAL_ERROR "format: no *.hpp or *.cpp found under ${SOURCE_DIR}")
endif()
execute_process(
  COMMAND ${CLANG_FORMAT} --dry-run -Werror --style=file ${files}
  WORKING_DIRECTORY ${SOURCE_DIR}
  RESULT_VARIABLE result
  ERROR_VARIABLE problems)
if(NOT result EQUAL 0)
  message("${problems}")
  message(FATAL_ERROR "format: files under ${SOURCE_DIR} differ from .clang-format (clang-format -i <file> fixes one)")
endif()
message(STATUS "format: ${count} files as .clang-format says")

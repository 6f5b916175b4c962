# Fails if the generated region of a document differs from what its program prints now.
#   cmake -DPROGRAM=<exe> -DARGS="a;b" -DDOC=<file.md> -DNAME=<region> -P check_generated_doc.cmake
# The region sits between "<!-- begin generated: NAME -->" and "<!-- end generated: NAME -->"; regenerate
# it with the program's own command (named in the document above the region).
execute_process(COMMAND ${PROGRAM} ${ARGS} OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} exited with ${rc}")
endif()
file(READ ${DOC} doc)
set(begin_marker "<!-- begin generated: ${NAME} -->\n")
set(end_marker "<!-- end generated: ${NAME} -->")
string(FIND "${doc}" "${begin_marker}" b)
string(FIND "${doc}" "${end_marker}" e)
if(b EQUAL -1 OR e EQUAL -1)
  message(FATAL_ERROR "${DOC} has no region '${NAME}' (markers ${begin_marker} ... ${end_marker})")
endif()
string(LENGTH "${begin_marker}" bl)
math(EXPR start "${b} + ${bl}")
math(EXPR len "${e} - ${start}")
string(SUBSTRING "${doc}" ${start} ${len} region)
if(NOT region STREQUAL generated)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${NAME}.generated "${generated}")
  message(FATAL_ERROR "${DOC}: region '${NAME}' is out of date; the program now prints "
                      "${CMAKE_CURRENT_BINARY_DIR}/${NAME}.generated")
endif()

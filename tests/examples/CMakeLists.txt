# What the example programs share (examples/support/), where it is more than glue.
if(TARGET domo_examples_support)
  domo_add_test(NAME examples_support LABEL core SOURCES trials_test.cpp LIBS domo_examples_support)
endif()

domo_add_test(NAME safety LABEL safety
  SOURCES hic_test.cpp contact_limits_test.cpp speed_limit_test.cpp safety_monitor_test.cpp invariant_monitor_test.cpp
  LIBS domo::safety)

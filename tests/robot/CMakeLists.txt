domo_add_test(NAME robot LABEL robot
  SOURCES robot_test.cpp person_touch_test.cpp fault_injection_test.cpp
  LIBS domo::robot)

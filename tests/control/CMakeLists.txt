domo_add_test(NAME control LABEL control
  SOURCES virtual_spring_test.cpp compliant_lower_test.cpp camera_reach_test.cpp bimanual_servo_test.cpp
          stiffness_requests_test.cpp stiffness_adapt_test.cpp
  LIBS domo::control)

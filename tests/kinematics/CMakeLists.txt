domo_add_test(NAME kinematics LABEL kinematics
  SOURCES swivel_ik_test.cpp
  LIBS domo::kinematics)

domo_add_test(NAME kinematics LABEL kinematics
  SOURCES swivel_ik_test.cpp wrist_aim_test.cpp canonical_postures_test.cpp head_controller_test.cpp
  LIBS domo::kinematics)

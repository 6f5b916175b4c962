domo_add_test(NAME actuation LABEL actuation
  SOURCES sea_model_test.cpp force_loop_test.cpp angle_controller_test.cpp
          joint_controller_test.cpp sea_rig_test.cpp
  LIBS domo::actuation)

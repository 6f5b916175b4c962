domo_add_test(NAME body LABEL body
  SOURCES robot_model_test.cpp kinematics_test.cpp dynamics_test.cpp arm_model_test.cpp cable_coupling_test.cpp
    urdf_validation_test.cpp self_collision_test.cpp
  LIBS domo::body)

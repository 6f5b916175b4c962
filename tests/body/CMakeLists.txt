domo_add_test(NAME body LABEL body
  SOURCES robot_model_test.cpp kinematics_test.cpp dynamics_test.cpp arm_model_test.cpp cable_coupling_test.cpp
    urdf_validation_test.cpp urdf_limits_test.cpp self_collision_test.cpp
  LIBS domo::body)

# data/domo.urdf as MuJoCo 2.2.2 sees it (only when the simulation layer's MuJoCo is configured).
if(TARGET mujoco::mujoco)
  domo_add_test(NAME body_mujoco LABEL body
    SOURCES mujoco_urdf_test.cpp
    LIBS domo::body mujoco::mujoco)
endif()

# domo::control — virtual springs and TipPose (§9.2.1), CameraReach and CompliantLower (§7.4),
# BimanualServo (§10.2.1), stiffness requests (§7.1).
domo_add_layer(control
  SOURCES camera_reach.cpp bimanual_servo.cpp stiffness_adapt.cpp
  DEPENDS domo::kinematics domo::robot)

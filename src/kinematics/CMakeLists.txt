# domo::kinematics — swivel-angle IK, canonical postures, head and gaze control (thesis §4.3.3,
# §4.5.2). FCL is reached only through domo::body's SelfCollision.
domo_add_layer(kinematics
  SOURCES swivel_ik.cpp canonical_postures.cpp head_controller.cpp arm_kit.cpp
  DEPENDS domo::body)

# domo::body — RobotModel from data/domo.urdf (urdfdom), kinematics, dynamics, FCL self-collision.
# urdfdom and FCL stay private: no public header includes them.
domo_add_layer(body
  SOURCES robot_model.cpp urdf_prescan.cpp kinematics.cpp arm_model.cpp self_collision.cpp
  DEPENDS domo::core
  PRIVATE_LIBS domo_ext_urdfdom fcl)

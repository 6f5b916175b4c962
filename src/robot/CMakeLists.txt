# The pluggable robot interface, its Slate bridge, the KinematicRobot test double and the FaultInjector
# (docs/robot-interface.md). OpenCV is public: camera frames carry cv::Mat.
domo_add_layer(robot
  SOURCES robot.cpp kinematic_robot.cpp robot_bridge.cpp person_touch_demo.cpp fault_injection.cpp
  DEPENDS domo::slate domo::body domo::actuation domo::vision
  PUBLIC_LIBS opencv_core)

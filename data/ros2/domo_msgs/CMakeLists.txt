# ROS 2 build of domo_msgs (colcon); not part of libdomo's own build.
cmake_minimum_required(VERSION 3.8)
project(domo_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  msg/JointCommand.msg msg/SesTarget.msg msg/SesTargets.msg msg/CameraFrame.msg msg/SkillStatus.msg
  msg/SpeechCommand.msg msg/Blob.msg
  DEPENDENCIES std_msgs geometry_msgs)
ament_package()

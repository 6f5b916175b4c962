<?xml version="1.0"?>
<!-- The ROS 2 message package for libdomo's own port messages (docs/ports.md, "Listening from
     ROS 2"). Copy this directory into a colcon workspace and build it; the generated types have the
     DDS names and layouts of src/ports/idl/domo_msgs.idl. -->
<package format="3">
  <name>domo_msgs</name>
  <version>0.1.0</version>
  <description>Messages of libdomo's Slate ports (Domo, Edsinger 2007)</description>
  <maintainer email="domo@example.org">libdomo</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>
  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>

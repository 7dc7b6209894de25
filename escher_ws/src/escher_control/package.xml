<?xml version="1.0"?>
<package format="3">
  <name>escher_control</name>
  <version>0.1.0</version>
  <description>The momentum controller: ESCHER's whole-body QP over feet and hands (thesis eq. 3.9-3.13, 4.1-4.5) as a ROS 2 node.</description>
  <maintainer email="escher@example.org">escher developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>escher_core</exec_depend>
  <exec_depend>escher_ros</exec_depend>
  <exec_depend>escher_interfaces</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

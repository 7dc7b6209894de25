<?xml version="1.0"?>
<package format="3">
  <name>escher_comms</name>
  <version>0.1.0</version>
  <description>The comms manager: PyBullet hardware stand-in publishing joint states, ankle wrenches, IMU and clock.</description>
  <maintainer email="escher@example.org">escher developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>escher_core</exec_depend>
  <exec_depend>escher_ros</exec_depend>
  <exec_depend>escher_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

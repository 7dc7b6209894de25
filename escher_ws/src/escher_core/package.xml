<?xml version="1.0"?>
<package format="3">
  <name>escher_core</name>
  <version>0.1.0</version>
  <description>Robot model, simulation world, whole-body control, friction estimation, state machines and bag I/O (no rclpy).</description>
  <maintainer email="escher@example.org">escher developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>pinocchio</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>python3-pybullet-pip</exec_depend>
  <exec_depend>python3-daqp-pip</exec_depend>
  <exec_depend>python3-highspy-pip</exec_depend>
  <exec_depend>python3-mcap-pip</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-viser-pip</exec_depend>
  <exec_depend>python3-ahrs-pip</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

<?xml version="1.0"?>
<package format="3">
  <name>escher_state</name>
  <version>0.1.0</version>
  <description>The floating-base state estimator: IMU propagation with leg-kinematics updates from the feet in contact (Bloesch et al. 2012, flat feet as Rotella et al. 2014).</description>
  <maintainer email="escher@example.org">escher developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>escher_core</exec_depend>
  <exec_depend>escher_ros</exec_depend>
  <exec_depend>escher_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

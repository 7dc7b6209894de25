<?xml version="1.0"?>
<package format="3">
  <name>escher_bringup</name>
  <version>0.1.0</version>
  <description>Starting the graph, the headless demo, bag tools and the three-link reproduction (the escher command).</description>
  <maintainer email="escher@example.org">escher developers</maintainer>
  <license>Apache-2.0</license>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>escher_core</exec_depend>
  <exec_depend>escher_interfaces</exec_depend>
  <exec_depend>escher_comms</exec_depend>
  <exec_depend>escher_motion</exec_depend>
  <exec_depend>escher_control</exec_depend>
  <exec_depend>escher_friction</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>escher_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

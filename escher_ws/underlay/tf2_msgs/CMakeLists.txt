# tf2_msgs/TFMessage only: PyPI has no ros-jazzy-tf2-msgs wheel, so `make setup` builds this
# message (what /tf and /tf_static carry) into the venv, the underlay a ROS install's apt package
# would be. On a full ROS 2 install use the real tf2_msgs instead (this one lacks its other types).
cmake_minimum_required(VERSION 3.16)
project(tf2_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TFMessage.msg"
  DEPENDENCIES geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()

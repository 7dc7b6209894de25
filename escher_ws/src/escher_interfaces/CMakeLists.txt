cmake_minimum_required(VERSION 3.16)
project(escher_interfaces)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/FrictionEstimate.msg"
  "msg/MotionState.msg"
  "msg/ContactSet.msg"
  "msg/HandWrenchSetpoint.msg"
  "msg/ControllerStatus.msg"
  "msg/Footstep.msg"
  "msg/FootstepPlan.msg"
  "msg/WalkStatus.msg"
  "msg/HandPoseTarget.msg"
  "msg/LookTarget.msg"
  "msg/PostureCommand.msg"
  "srv/EstimateFriction.srv"
  "srv/SetBehavior.srv"
  "srv/SetContact.srv"
  "srv/ApplyWrench.srv"
  "srv/WalkTo.srv"
  "srv/Footsteps.srv"
  "srv/InjectFault.srv"
  DEPENDENCIES std_msgs geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()

# A walk the motion manager hands the momentum controller, which runs it tick by tick.
std_msgs/Header header   # stamp: when it was planned; frame_id "world"
uint32 plan_id           # > 0, new for every walk
float64 start_time       # s of sim time: the walk starts on the first tick at or after it
Footstep[] steps         # world frame, on the ground the robot stands on

# The momentum controller's progress on the last FootstepPlan (escher_core.locomotion.runner).
uint8 IDLE=0             # no walk requested yet
uint8 WAITING=1          # requested, waiting for its start time
uint8 WALKING=2
uint8 DONE=3             # every step landed and the DCM came to rest over the final stance
uint8 FAILED=4           # not started or given up: the message says why
std_msgs/Header header
uint32 plan_id
uint8 state
string phase             # standing, double_support, single_support_left, single_support_right, stopping
uint32 steps_done
uint32 steps_planned
float64 start_time       # s of sim time, the tick the walk started on (NaN before)
string message

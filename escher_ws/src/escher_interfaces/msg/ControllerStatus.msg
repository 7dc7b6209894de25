# One momentum controller tick.
std_msgs/Header header
bool active            # false while the robot is in joint hold
bool fallback          # true when the QP failed and a safe command was sent
string qp_status
string message
float64 solve_time     # s, model update + QP build + solve
float64 max_constraint_violation   # of the solution in the QP's own constraints
string[] contacts
geometry_msgs/Wrench[] desired_wrenches    # per contact, contact frame
float64[] friction     # mu per contact in use
geometry_msgs/Point com
geometry_msgs/Point dcm
geometry_msgs/Point com_reference   # the DCM task's references (a walk's plan while walking)
geometry_msgs/Point dcm_reference
geometry_msgs/Point vrp_reference   # of the reference alone (eq. 3.5)
geometry_msgs/Point vrp             # commanded (with the DCM feedback)

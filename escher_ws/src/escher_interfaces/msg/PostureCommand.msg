# A posture the motion manager sets for the momentum controller's posture task (Freeze holds the
# current one, Soft Stop moves the arms to a safe one).
std_msgs/Header header
string[] name            # joints (the others keep their reference)
float64[] position       # rad
float64 duration         # s of the minimum-jerk move; 0 = at once

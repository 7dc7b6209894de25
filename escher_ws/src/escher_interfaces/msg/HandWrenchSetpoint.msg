# Desired wrench at a hand contact, in the hand contact frame (z = surface normal), N and N*m.
std_msgs/Header header
string hand            # the hand contact: "left_hand" or "right_hand"
geometry_msgs/Wrench wrench
float64 weight         # task weight scale in [0, 1]; 0 releases the setpoint

# Desired wrench at a hand contact, in the hand contact frame (z = surface normal), N and N*m.
std_msgs/Header header
string hand            # "left" or "right"
geometry_msgs/Wrench wrench
float64 weight         # task weight scale in [0, 1]; 0 releases the setpoint

# A pose the momentum controller's hand pose task moves a free palm frame to (Cartesian teleop).
std_msgs/Header header   # frame_id "world"
string hand              # the hand contact: "left_hand" or "right_hand"
geometry_msgs/Pose pose  # of the palm frame (l_palm / r_palm), world
float64 duration         # s of the minimum-jerk move there
bool active              # false: no target (the arm holds where it is)

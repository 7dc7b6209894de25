# The contacts the momentum controller may use, with their loading weight in [0, 1].
# Names: "left_foot", "right_foot", "left_hand", "right_hand".
std_msgs/Header header
string[] names
float64[] weights

# A point the momentum controller's look task turns the head's x axis to (Look).
std_msgs/Header header   # frame_id "world"
geometry_msgs/Point point  # m, world
bool active              # false: no target (the neck holds where it is)

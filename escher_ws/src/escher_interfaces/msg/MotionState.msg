# State of the motion manager's four machines (thesis Table 3.1) and the hand contacts.
std_msgs/Header header
string behavior        # e.g. "stand", "stand_manipulate", "multi_contact"
string locomotion
string manipulation
string attention
string[] contacts      # hands currently in contact ("left", "right")
float64[] contact_weights   # loading of each contact in [0, 1]
string message         # why the last transition happened

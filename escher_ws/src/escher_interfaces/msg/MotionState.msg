# State of the motion manager's four machines (thesis Table 3.1) and the hand contacts.
#
# Codes: why a request (SetBehavior, SetContact) was answered as it was, and why the state last
# changed (`code` below); escher_core.motion.codes.MotionCode has the same values.
uint8 OK=0                      # the request is done or under way
uint8 INVALID_REQUEST=1         # a malformed value (behavior, hand, in_contact, normal_force)
uint8 NOT_SUPPORTED=2           # a behavior whose motion is not built (get_up)
uint8 ILLEGAL_TRANSITION=3      # not in the transition table from the current behavior
uint8 DETECTION_ONLY=4          # fall is entered by detection, never by request
uint8 NO_STATE_ESTIMATE=5       # no fresh state estimate yet: retry later
uint8 NOT_STABLE=6              # the stable-stand condition does not hold yet: retry later
uint8 NEEDS_CONTACT=7           # multi_contact is entered by set_contact in stand_manipulate
uint8 WRONG_BEHAVIOR=8          # not accepted in the current behavior
uint8 LEAVING_MULTI_CONTACT=9   # the hands are deloading: wait for stand_manipulate
uint8 HAND_DELOADING=10         # that hand is deloading: wait until it is released
uint8 FORCE_LIMIT=11            # normal_force over the motion manager's max_normal_force
uint8 HAND_MOVING=12            # the hand moves faster than the slip threshold
uint8 NOT_IN_CONTACT=13         # a release of a hand that is not in contact
uint8 BEYOND_LIMITS=14          # a walk goal or footstep beyond the step limits (the message names the limit)
uint8 WALKING=15                # a walk or step list is under way: wait until it ends
uint8 OUT_OF_REACH=16           # a Cartesian teleop or look target the arm or neck cannot reach
uint8 STARTED=20
uint8 REQUESTED=21              # a request changed the behavior or a hand contact
uint8 FALL_DETECTED=22
uint8 SLIP_DETECTED=23          # the slip safeguard ended a hand's contact (thesis 4.3.2)
uint8 STATE_ESTIMATE_STALE=24   # the state estimate is too old: the hands are deloaded
uint8 HAND_RELEASED=25          # a hand deloaded and released
uint8 TIME_WENT_BACK=26         # sim time went back (a reset)
uint8 AUTO_STAND=27             # auto_stand_time reached
uint8 COM_OUTSIDE_SUPPORT=28    # the CoM's ground projection left the support region
uint8 COM_INSIDE_SUPPORT=29     # ... and is back inside it
uint8 WALK_STARTED=30           # the controller started a walk or step list
uint8 WALK_DONE=31              # every step landed and the robot stands
uint8 WALK_FAILED=32            # the controller did not start a walk or gave it up
uint8 SOFT_STOP_DONE=33         # the arms reached the safe posture: soft_stop -> stand
std_msgs/Header header
string behavior        # e.g. "stand", "stand_manipulate", "multi_contact"
string locomotion
string manipulation
string attention
string[] contacts      # hands currently in contact ("left_hand", "right_hand")
float64[] contact_weights   # loading of each contact in [0, 1]
string message         # why the last transition happened (or the last event)
uint8 code             # ... as a code (the constants above)
string gait_phase      # walk/step: standing, double_support, single_support_left, single_support_right, stopping
uint32 plan_id         # the last walk or step list (0: none yet)
uint32 steps_done      # of that plan
uint32 steps_planned

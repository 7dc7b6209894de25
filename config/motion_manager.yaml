# Motion manager (thesis 3.2.1, Table 3.1, 4.3.2): the one definition of its parameters
# (generate_parameter_library format, escher_core/params.py). SI units: s, N, N/s, m, m/s, rad.
# Override at start with `--ros-args -p NAME:=VALUE` or a ROS 2 parameter file (--params-file).
motion_manager:
  use_sim_time:
    type: bool
    default_value: true
    description: "run on /clock (the comms manager's sim time), as the whole graph does"
  update_rate:
    type: double
    default_value: 200.0
    description: "Hz of sim time: at most this many ticks per s (driven by joint_states)"
    validation:
      gt<>: [0.0]
  urdf:
    type: string
    default_value: ""
    description: "robot URDF; empty = robot_description/escher.urdf"
  initial_behavior:
    type: string
    default_value: stand_prep
    description: "behavior at start: stand_prep or idle (any spelling of a Table 3.1 name)"
  auto_stand_time:
    type: double
    default_value: -1.0
    description: "s of sim time; >= 0: go stand_prep -> stand once stable at or after it; < 0: off"
  # multi-contact loading (4.3.2)
  default_normal_force:
    type: double
    default_value: 15.0
    description: "N, the hand normal force of a set_contact with normal_force = 0 (at most max_normal_force)"
    validation:
      gt<>: [0.0]
  max_normal_force:
    type: double
    default_value: 50.0
    description: "N, the largest hand normal force accepted"
    validation:
      gt<>: [0.0]
  load_ramp_time:
    type: double
    default_value: 1.5
    description: "s, loading and deloading each take at least this long"
    validation:
      gt_eq<>: [1.0]
  max_hand_force_rate:
    type: double
    default_value: 20.0
    description: "N/s, arm force-rate limit of the normal-force ramp"
    validation:
      gt<>: [0.0]
  hand_task_weight_free:
    type: double
    default_value: 0.1
    description: "hand task weight scale of a hand out of contact"
    validation:
      bounds<>: [0.0, 1.0]
  hand_task_weight_contact:
    type: double
    default_value: 1.0
    description: "hand task weight scale of a hand loaded in multi_contact (raised with the loading)"
    validation:
      bounds<>: [0.0, 1.0]
  # slip safeguard (4.3.2)
  slip_velocity_threshold:
    type: double
    default_value: 0.1
    description: "m/s, palm speed that ends multi-contact on that hand (thesis 4.3.2)"
    validation:
      gt<>: [0.0]
  slip_debounce_time:
    type: double
    default_value: 0.02
    description: "s the palm speed must stay above the threshold before the safeguard trips"
    validation:
      gt_eq<>: [0.0]
  # the support region (thesis 5.1, 5.5): the static-equilibrium CoM region of the contacts
  # holding the robot, with the controller's friction.<contact> and limits.*_max_force
  controller_node:
    type: string
    default_value: momentum_controller
    description: "the controller whose friction and force-limit parameters the support region uses (a node name, relative)"
    read_only: true
  support_region_rate:
    type: double
    default_value: 50.0
    description: "Hz of sim time: at most this many checks (and recomputations) of the support region per s"
    validation:
      gt<>: [0.0]
  support_position_tolerance:
    type: double
    default_value: 0.005
    description: "m, a contact frame that moved this far recomputes the support region"
    validation:
      gt_eq<>: [0.0]
  support_angle_tolerance:
    type: double
    default_value: 0.02
    description: "rad (about), a contact frame that turned this far recomputes the support region"
    validation:
      gt_eq<>: [0.0]
  com_outside_margin:
    type: double
    default_value: 0.01
    description: "m, a CoM ground projection this far outside the support region is reported (COM_OUTSIDE_SUPPORT)"
    validation:
      gt_eq<>: [0.0]
  # fall detection
  fall_dcm_margin:
    type: double
    default_value: 0.05
    description: "m, a DCM this far outside the support region is a fall"
    validation:
      gt_eq<>: [0.0]
  fall_tilt_limit:
    type: double
    default_value: 0.6
    description: "rad, a base tilt from vertical beyond this is a fall"
    validation:
      gt<>: [0.0]
      lt_eq<>: [3.141592653589793]
  fall_debounce_time:
    type: double
    default_value: 0.05
    description: "s a fall condition must hold"
    validation:
      gt_eq<>: [0.0]
  fall_detection_in_joint_hold:
    type: bool
    default_value: false
    description: "also detect falls in stand_prep and idle"
  # the stable-stand guard of stand and the complex states (3.2.1)
  stable_dcm_margin:
    type: double
    default_value: 0.01
    description: "m, the DCM and the CoM ground projection must be at least this far inside the support region"
  stable_tilt_limit:
    type: double
    default_value: 0.2
    description: "rad, largest base tilt of a stable stand"
    validation:
      gt<>: [0.0]
      lt_eq<>: [3.141592653589793]
  min_stand_time:
    type: double
    default_value: 0.5
    description: "s in stand before stand_manipulate or stand_cartesian_teleop"
    validation:
      gt_eq<>: [0.0]
  state_timeout:
    type: double
    default_value: 0.5
    description: "s; older joint states or odometry count as none"
    validation:
      gt<>: [0.0]
  # walking and stepping (Table 3.1 Walk, Step): the step limits and default timing
  # (escher_core.locomotion.footsteps.StepLimits; every walk_to goal and footstep list is checked
  # against them). The issue's nominal 0.25 m and 0.8 + 0.2 s walk 2 m at 0.19 m/s; these defaults
  # walk 2 m at 0.30 m/s (docs/usage.md).
  max_step_length:
    type: double
    default_value: 0.30
    description: "m, forward reach of a landing sole ahead of the other one (its frame)"
    validation:
      bounds<>: [0.05, 0.6]
  max_step_backward:
    type: double
    default_value: 0.15
    description: "m, the same backwards"
    validation:
      bounds<>: [0.0, 0.4]
  step_width:
    type: double
    default_value: 0.20
    description: "m, nominal lateral spacing of the two sole frames (the planner's)"
    validation:
      bounds<>: [0.12, 0.5]
  min_step_width:
    type: double
    default_value: 0.16
    description: "m, the smallest lateral spacing a step may land at"
    validation:
      bounds<>: [0.12, 0.5]
  max_step_width:
    type: double
    default_value: 0.40
    description: "m, the largest lateral spacing a step may land at"
    validation:
      bounds<>: [0.12, 0.8]
  max_step_turn:
    type: double
    default_value: 0.3490658503988659
    description: "rad, largest yaw of a landing sole relative to the other one (20 deg)"
    validation:
      bounds<>: [0.0, 0.8]
  single_support:
    type: double
    default_value: 0.6
    description: "s, default swing time of a step"
    validation:
      bounds<>: [0.3, 5.0]
  double_support:
    type: double
    default_value: 0.15
    description: "s, default double support between steps"
    validation:
      bounds<>: [0.05, 5.0]
  max_steps:
    type: int
    default_value: 60
    description: "most footsteps of one walk"
    validation:
      bounds<>: [1, 200]
  walk_start_delay:
    type: double
    default_value: 0.1
    description: "s of sim time between accepting a walk and its start (the plan reaches the controller first)"
    validation:
      bounds<>: [0.0, 5.0]
  walk_ack_timeout:
    type: double
    default_value: 1.0
    description: "s after a walk's start time without the controller's word on it: the walk failed"
    validation:
      gt<>: [0.0]
  # Stand Cartesian Teleop, Look, Soft Stop (Table 3.1)
  teleop_hand:
    type: string
    default_value: right_hand
    description: "the hand motion_manager/hand_pose_target moves: left_hand or right_hand"
    validation:
      one_of<>: [["left_hand", "right_hand"]]
  cartesian_speed:
    type: double
    default_value: 0.2
    description: "m/s, mean palm speed of a Cartesian teleop move"
    validation:
      gt<>: [0.0]
  cartesian_rotation_speed:
    type: double
    default_value: 1.0
    description: "rad/s, mean palm turn rate of a Cartesian teleop move"
    validation:
      gt<>: [0.0]
  cartesian_min_time:
    type: double
    default_value: 1.0
    description: "s, shortest Cartesian teleop move"
    validation:
      gt<>: [0.0]
  max_hand_reach:
    type: double
    default_value: 0.65
    description: "m, largest distance of a palm target from its shoulder (the arm reaches 0.63 m)"
    validation:
      gt<>: [0.0]
  soft_stop_posture:
    type: string
    default_value: nominal_stance
    description: "the safe posture Soft Stop moves the arms to (escher_core.model.postures)"
  soft_stop_speed:
    type: double
    default_value: 0.5
    description: "rad/s, largest mean joint speed of the Soft Stop arm move"
    validation:
      gt<>: [0.0]
  soft_stop_min_time:
    type: double
    default_value: 1.0
    description: "s, shortest Soft Stop arm move"
    validation:
      gt<>: [0.0]
  soft_stop_settle_time:
    type: double
    default_value: 0.5
    description: "s after the Soft Stop move before stand"
    validation:
      gt_eq<>: [0.0]

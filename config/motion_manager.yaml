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

# Motion manager (thesis 3.2.1, Table 3.1, 4.3.2). SI units: s, N, N/s, m, m/s, rad.
motion_manager:
  ros__parameters:
    use_sim_time: true
    update_rate: 200.0               # Hz of sim time: at most this many ticks per s (driven by /joint_states)
    urdf: ""                         # robot URDF; "" = robot_description/escher.urdf
    initial_behavior: stand_prep
    auto_stand_time: -1.0            # s of sim time; >= 0: go stand_prep -> stand once stable at/after it
    # multi-contact loading
    default_normal_force: 15.0       # N, set_contact with normal_force = 0
    max_normal_force: 50.0           # N
    load_ramp_time: 1.5              # s, >= 1.0: loading and deloading each take at least this long
    max_hand_force_rate: 20.0        # N/s, arm force-rate limit
    hand_task_weight_free: 0.1       # hand task weight scale out of contact, [0, 1]
    hand_task_weight_contact: 1.0    # ... when loaded in multi_contact (raised with the loading)
    # slip safeguard
    slip_velocity_threshold: 0.1     # m/s (thesis 4.3.2)
    slip_debounce_time: 0.02         # s above the threshold before it trips
    # fall detection
    fall_dcm_margin: 0.05            # m outside the support polygon
    fall_tilt_limit: 0.6             # rad from vertical
    fall_debounce_time: 0.05         # s
    fall_detection_in_joint_hold: false
    # stable-stand guard for stand and the complex states
    stable_dcm_margin: 0.01          # m inside the support polygon
    stable_tilt_limit: 0.2           # rad
    min_stand_time: 0.5              # s in stand before stand_manipulate / stand_cartesian_teleop
    state_timeout: 0.5               # s; older joint states / odometry count as none

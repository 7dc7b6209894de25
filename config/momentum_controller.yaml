# Momentum controller (thesis eq. 3.2-3.13, 4.1-4.5): weights, gains, limits and QP settings.
# Nested keys become dotted ROS parameter names (e.g. weights.contact).
momentum_controller:
  ros__parameters:
    control_rate: 1000.0          # Hz, one QP per joint-state message
    settle_time: 1.0              # s of joint hold (sim time) before the controller takes over (no motion manager)
    settle_wall_time: 5.0         # s of wall time after start at least (lets a latched contact set arrive first)
    posture: nominal_stance       # posture-task reference (escher_core.model.postures)
    friction:                     # mu per contact (inner pyramid)
      left_foot: 0.8
      right_foot: 0.8
      left_hand: 0.2
      right_hand: 0.2
    dcm:
      omega: 0.0                  # 1/s, DCM natural frequency; 0 = sqrt(g / CoM height at handover)
      k_xi: 4.0                   # 1/s, DCM error feedback (eq. 3.5 with the VRP as control)
      k_xi_z: 6.0                 # 1/s, same for the vertical axis
      com_ramp_time: 3.0          # s, duration of a commanded CoM shift (smooth minimum-jerk)
    weights:                      # soft priorities (eq. 3.9), acceleration units (m/s^2, rad/s^2)
      momentum_linear: 10.0
      momentum_angular: 0.1
      pelvis_orientation: 10.0
      contact: 1000.0             # contact points not accelerating
      hand_wrench: 1.0            # per N^2, when a setpoint is active
      hand_torque: 0.01           # moment part of the hand wrench setpoint
      posture: 1.0                # arms, hands, torso, head
      posture_legs: 0.0001        # legs (they serve the momentum task: CoM and pelvis set them)
      swing_foot: 100.0           # a foot in the air follows its swing trajectory (position)
      swing_foot_rotation: 30.0   # same, orientation
      hand_pose: 30.0             # Cartesian teleop: a free palm follows its commanded pose (position)
      hand_pose_rotation: 10.0    # same, orientation
      look: 10.0                  # Look: the head's x axis to the commanded point (neck joints)
      lambda_qdd: 0.0001
      lambda_rho: 0.000001
    gains:
      pelvis_kp: 100.0
      pelvis_kd: 20.0
      angular_momentum_kd: 2.0    # 1/s
      posture_kp: 100.0
      posture_kd: 20.0
      contact_kd: 20.0            # 1/s, damps residual contact velocity
      swing_kp: 400.0             # 1/s^2, swing-foot position error feedback
      swing_kd: 40.0              # 1/s
      swing_rotation_kp: 300.0    # 1/s^2, swing-foot orientation
      swing_rotation_kd: 35.0     # 1/s
      hand_pose_kp: 200.0         # 1/s^2, palm position error feedback (Cartesian teleop)
      hand_pose_kd: 28.0          # 1/s
      hand_pose_rotation_kp: 200.0  # 1/s^2, palm orientation
      hand_pose_rotation_kd: 28.0   # 1/s
      look_kp: 100.0              # 1/s^2, gaze error feedback
      look_kd: 20.0               # 1/s
    limits:
      hand_max_force: 150.0       # N, total force of one hand (sum of its rho)
      foot_max_force: 2000.0      # N, total force of one foot
      joint_horizon: 0.1          # s, T of eq. 3.11
      qdd_max: 1000.0             # rad/s^2, bound on every joint acceleration
    qp:
      eps_abs: 0.00001
      eps_rel: 0.00001
      max_iter: 4000
      polish: false
      max_violation: 0.05         # largest accepted constraint residual of a solution (N, N m; 1e-4 of the weight)
    fallback:
      hold_ticks: 50              # ticks the previous command is repeated before joint PD
      kp: 300.0
      kd: 10.0

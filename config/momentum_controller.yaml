# Momentum controller (thesis eq. 3.2-3.13, 4.1-4.5): the one definition of its parameters
# (generate_parameter_library format, escher_core/params.py; groups make dotted names:
# friction.right_hand, weights.contact). SI units: s, N, m, rad; weights are per squared residual
# of their task (acceleration units, m/s^2 or rad/s^2, unless said). Every parameter can be changed
# at run time through the parameter services; the controller uses it from the next tick.
momentum_controller:
  use_sim_time:
    type: bool
    default_value: false
    description: "the controller times each tick by its joint state's stamp (sim time) and needs no /clock; true puts its own ROS time (logs) on /clock"
  control_rate:
    type: double
    default_value: 1000.0
    description: "Hz, the rate of the joint states it answers (one QP per joint-state message)"
    validation:
      gt<>: [0.0]
  settle_time:
    type: double
    default_value: 1.0
    description: "s of joint hold (sim time) after the first joint state before the controller takes over (no motion manager)"
    validation:
      gt_eq<>: [0.0]
  settle_wall_time:
    type: double
    default_value: 5.0
    description: "s of wall time after start at least before that takeover (lets a latched contact set arrive first)"
    validation:
      gt_eq<>: [0.0]
  posture:
    type: string
    default_value: nominal_stance
    description: "the posture task's reference: a posture name of escher_core.model.postures (nominal_stance, hand_on_box, ...)"
    validation:
      not_empty<>: []
  friction:
    left_foot:
      type: double
      default_value: 0.8
      description: "mu of the left sole (inner friction pyramid)"
      validation:
        gt_eq<>: [0.0]
        lt<>: [10.0]
    right_foot:
      type: double
      default_value: 0.8
      description: "mu of the right sole (inner friction pyramid)"
      validation:
        gt_eq<>: [0.0]
        lt<>: [10.0]
    left_hand:
      type: double
      default_value: 0.2
      description: "mu of the left palm pad (inner friction pyramid); the friction estimator sets it"
      validation:
        gt_eq<>: [0.0]
        lt<>: [10.0]
    right_hand:
      type: double
      default_value: 0.2
      description: "mu of the right palm pad (inner friction pyramid); the friction estimator sets it"
      validation:
        gt_eq<>: [0.0]
        lt<>: [10.0]
  dcm:
    omega:
      type: double
      default_value: 0.0
      description: "1/s, the DCM natural frequency; 0 = sqrt(g / CoM height above the feet) at takeover"
      validation:
        gt_eq<>: [0.0]
    k_xi:
      type: double
      default_value: 4.0
      description: "1/s, horizontal DCM error feedback (eq. 3.5, the VRP as control)"
      validation:
        gt_eq<>: [0.0]
    k_xi_z:
      type: double
      default_value: 6.0
      description: "1/s, vertical DCM error feedback"
      validation:
        gt_eq<>: [0.0]
    com_ramp_time:
      type: double
      default_value: 3.0
      description: "s, duration of a commanded CoM shift (minimum jerk)"
      validation:
        gt<>: [0.0]
  weights:
    momentum_linear:
      type: double
      default_value: 10.0
      description: "linear momentum task (the DCM, eq. 3.9), per (m/s^2)^2 of the CoM acceleration"
      validation:
        gt_eq<>: [0.0]
    momentum_angular:
      type: double
      default_value: 0.1
      description: "angular momentum damping task, per (N m / kg)^2 (the rate of change of k over the mass)"
      validation:
        gt_eq<>: [0.0]
    pelvis_orientation:
      type: double
      default_value: 10.0
      description: "pelvis orientation task, per (rad/s^2)^2"
      validation:
        gt_eq<>: [0.0]
    contact:
      type: double
      default_value: 1000.0
      description: "loaded contact points not accelerating, per (m/s^2)^2"
      validation:
        gt_eq<>: [0.0]
    hand_wrench:
      type: double
      default_value: 1.0
      description: "hand force setpoint, per N^2, while a setpoint is active"
      validation:
        gt_eq<>: [0.0]
    hand_torque:
      type: double
      default_value: 0.01
      description: "moment part of the hand wrench setpoint, per (N m)^2"
      validation:
        gt_eq<>: [0.0]
    posture:
      type: double
      default_value: 1.0
      description: "posture task of the arms, hands, torso and head, per (rad/s^2)^2"
      validation:
        gt_eq<>: [0.0]
    posture_legs:
      type: double
      default_value: 0.0001
      description: "posture task of the legs, per (rad/s^2)^2 (they serve the momentum task: CoM and pelvis set them)"
      validation:
        gt_eq<>: [0.0]
    swing_foot:
      type: double
      default_value: 100.0
      description: "swing-foot task position (eq. 3.6 on the sole of a foot in the air following its swing trajectory), per (m/s^2)^2"
      validation:
        gt_eq<>: [0.0]
    swing_foot_rotation:
      type: double
      default_value: 30.0
      description: "swing-foot task orientation, per (rad/s^2)^2"
      validation:
        gt_eq<>: [0.0]
    hand_pose:
      type: double
      default_value: 30.0
      description: "Cartesian teleop: a free palm following its commanded pose (position), per (m/s^2)^2"
      validation:
        gt_eq<>: [0.0]
    hand_pose_rotation:
      type: double
      default_value: 10.0
      description: "Cartesian teleop: the palm's orientation, per (rad/s^2)^2"
      validation:
        gt_eq<>: [0.0]
    look:
      type: double
      default_value: 10.0
      description: "Look: the head's x axis to the commanded point (neck joints), per (rad/s^2)^2"
      validation:
        gt_eq<>: [0.0]
    lambda_qdd:
      type: double
      default_value: 0.0001
      description: "regularization of the joint accelerations, per (rad/s^2)^2"
      validation:
        gt_eq<>: [0.0]
    lambda_rho:
      type: double
      default_value: 0.000001
      description: "regularization of the friction-pyramid force coefficients rho, per N^2"
      validation:
        gt_eq<>: [0.0]
  gains:
    pelvis_kp:
      type: double
      default_value: 100.0
      description: "1/s^2, pelvis orientation stiffness"
      validation:
        gt_eq<>: [0.0]
    pelvis_kd:
      type: double
      default_value: 20.0
      description: "1/s, pelvis orientation damping"
      validation:
        gt_eq<>: [0.0]
    angular_momentum_kd:
      type: double
      default_value: 2.0
      description: "1/s, centroidal angular momentum damping"
      validation:
        gt_eq<>: [0.0]
    posture_kp:
      type: double
      default_value: 100.0
      description: "1/s^2, posture task stiffness"
      validation:
        gt_eq<>: [0.0]
    posture_kd:
      type: double
      default_value: 20.0
      description: "1/s, posture task damping"
      validation:
        gt_eq<>: [0.0]
    free_posture_kp:
      type: double
      default_value: 900.0
      description: "1/s^2, posture task stiffness of the free arms (no loaded contact, not given to the hand pose task) and the neck: light joints the model gets wrong by percents need a stiffer servo"
      validation:
        gt_eq<>: [0.0]
    free_posture_kd:
      type: double
      default_value: 60.0
      description: "1/s, posture task damping of the free arms and the neck"
      validation:
        gt_eq<>: [0.0]
    posture_ki:
      type: double
      default_value: 3000.0
      description: "1/s^3, posture task integral gain on the free arms and the neck: it takes up what the model's masses get wrong (with PD alone at Kp 100 a forearm roll joint sat 44 deg off under 3 % mass and 5 mm centre-of-mass error); stable while free_posture_kd * free_posture_kp > posture_ki"
      validation:
        gt_eq<>: [0.0]
    posture_integral_limit:
      type: double
      default_value: 600.0
      description: "rad/s^2, largest joint acceleration the posture integral may add (anti-windup)"
      validation:
        gt_eq<>: [0.0]
    contact_kd:
      type: double
      default_value: 20.0
      description: "1/s, damping of a loaded contact's residual velocity"
      validation:
        gt_eq<>: [0.0]
    swing_kp:
      type: double
      default_value: 400.0
      description: "1/s^2, swing-foot position error feedback"
      validation:
        gt_eq<>: [0.0]
    swing_kd:
      type: double
      default_value: 40.0
      description: "1/s, swing-foot velocity error feedback"
      validation:
        gt_eq<>: [0.0]
    swing_rotation_kp:
      type: double
      default_value: 300.0
      description: "1/s^2, swing-foot orientation error feedback"
      validation:
        gt_eq<>: [0.0]
    swing_rotation_kd:
      type: double
      default_value: 35.0
      description: "1/s, swing-foot angular velocity error feedback"
      validation:
        gt_eq<>: [0.0]
    hand_pose_kp:
      type: double
      default_value: 200.0
      description: "1/s^2, palm position error feedback (Cartesian teleop)"
      validation:
        gt_eq<>: [0.0]
    hand_pose_kd:
      type: double
      default_value: 28.0
      description: "1/s, palm velocity error feedback (Cartesian teleop)"
      validation:
        gt_eq<>: [0.0]
    hand_pose_rotation_kp:
      type: double
      default_value: 200.0
      description: "1/s^2, palm orientation error feedback (Cartesian teleop)"
      validation:
        gt_eq<>: [0.0]
    hand_pose_rotation_kd:
      type: double
      default_value: 28.0
      description: "1/s, palm angular velocity error feedback (Cartesian teleop)"
      validation:
        gt_eq<>: [0.0]
    look_kp:
      type: double
      default_value: 100.0
      description: "1/s^2, gaze error feedback (Look)"
      validation:
        gt_eq<>: [0.0]
    look_kd:
      type: double
      default_value: 20.0
      description: "1/s, gaze rate feedback (Look)"
      validation:
        gt_eq<>: [0.0]
  limits:
    hand_max_force:
      type: double
      default_value: 150.0
      description: "N, total force of one hand (sum of its rho), scaled by its loading weight"
      validation:
        gt<>: [0.0]
    foot_max_force:
      type: double
      default_value: 2000.0
      description: "N, total force of one foot, scaled by its loading weight"
      validation:
        gt<>: [0.0]
    joint_horizon:
      type: double
      default_value: 0.1
      description: "s, T of the joint limit constraint (eq. 3.11)"
      validation:
        gt<>: [0.0]
    qdd_max:
      type: double
      default_value: 1000.0
      description: "rad/s^2, bound on every joint acceleration"
      validation:
        gt<>: [0.0]
  qp:
    eps_abs:
      type: double
      default_value: 0.00001
      description: "DAQP primal feasibility tolerance (primal_tol: N m, N, rad/s^2 of a constraint row)"
      validation:
        gt<>: [0.0]
    max_iter:
      type: int
      default_value: 4000
      description: "DAQP iteration limit per tick (active-set changes)"
      validation:
        gt_eq<>: [1]
    max_violation:
      type: double
      default_value: 0.05
      description: "N, N m: largest accepted constraint residual of a solution (1e-4 of the weight); larger is a failed tick"
      validation:
        gt<>: [0.0]
  fallback:
    hold_ticks:
      type: int
      default_value: 50
      description: "ticks a failed solve repeats the previous command before the joint PD takes over"
      validation:
        gt_eq<>: [0]
    kp:
      type: double
      default_value: 300.0
      description: "N m/rad, joint PD stiffness of the fallback and of joint hold"
      validation:
        gt_eq<>: [0.0]
    kd:
      type: double
      default_value: 10.0
      description: "N m s/rad, joint PD damping of the fallback and of joint hold"
      validation:
        gt_eq<>: [0.0]

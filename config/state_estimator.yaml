# State estimator (issue 15): the floating base from the IMU, the leg kinematics and the ankle F/T
# contact detection (escher_core/state: Bloesch et al. 2012 with the flat feet of Rotella et al.
# 2014). The one definition of its parameters (generate_parameter_library format,
# escher_core/params.py). SI units. The filter's noise figures are what the sensors' classes are
# specified to do (config/sensors_realistic.yaml justifies them), not the draw of one robot.
state_estimator:
  use_sim_time:
    type: bool
    default_value: true
    description: "run on /clock (the comms manager's sim time), as the whole graph does"
  initial_xy:
    type: double_array
    default_value: [0.0, 0.0]
    description: "m, where the pelvis origin stands on the ground plane at the start (the operator says so; REP 105's odom frame starts there)"
    read_only: true
  initial_yaw:
    type: double
    default_value: 0.0
    description: "rad, the pelvis heading at the start (nothing observes yaw: it is given)"
    read_only: true
  ground_height:
    type: double
    default_value: 0.0
    description: "m, height of the level ground the soles stand on at the start"
    read_only: true
  stale_after:
    type: double
    default_value: 0.05
    description: "s of sim time a sensor topic may be filled from its previous message (lost or silent, issue 18) before the estimator warns that it is stale, naming it; an IMU that repeats one reading this long (frozen, or silent with its last message standing in) is stale: the filter runs on leg odometry (imu_stale_accel_noise_density, kinematic_velocity_std) until it reads a new value"
    read_only: true
    validation:
      gt<>: [0.0]
  # IMU noise model (continuous-time; per sample: density / sqrt(dt), walk * sqrt(dt))
  accel_noise_density:
    type: double
    default_value: 9.8e-4
    description: "m/s^2/sqrt(Hz), accelerometer white noise (3DM-GX5-25 class: 100 ug/sqrt(Hz))"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  gyro_noise_density:
    type: double
    default_value: 8.7e-5
    description: "rad/s/sqrt(Hz), gyro white noise (0.005 deg/s/sqrt(Hz))"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  accel_bias_walk:
    type: double
    default_value: 4.0e-5
    description: "m/s^2/sqrt(s), accelerometer bias random walk"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  gyro_bias_walk:
    type: double
    default_value: 4.0e-6
    description: "rad/s/sqrt(s), gyro bias random walk"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  accel_bias_std:
    type: double
    default_value: 0.02
    description: "m/s^2, prior std of the accelerometer turn-on bias (+-0.002 g)"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  gyro_bias_std:
    type: double
    default_value: 7.0e-4
    description: "rad/s, prior std of the gyro turn-on bias (+-0.04 deg/s)"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  # the feet: how far a stance foot may move (a random walk), and the leg-kinematics noise
  foot_position_walk:
    type: double
    default_value: 1.0e-3
    description: "m/sqrt(s), random walk of a stance sole's position (slip, sole compliance)"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  foot_rotation_walk:
    type: double
    default_value: 1.0e-3
    description: "rad/sqrt(s), random walk of a stance sole's tilt (roll and pitch: the sole pressed flat on the ground)"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  single_support_yaw_walk:
    type: double
    default_value: 5.0e-2
    description: "rad/sqrt(s), random walk of the yaw (about the ground normal) of a sole that carries the robot alone: one flat sole's torsional friction is the first constraint to yield (in single support the swing leg's yaw torque turned the simulated stance sole by up to 1.5 deg in 0.25 s, issue 15) and the gyro then carries the heading; on both feet the pair resists yaw and foot_rotation_walk holds"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  kinematic_position_std:
    type: double
    default_value: 1.0e-3
    description: "m, std per axis of the sole position the encoders give in the IMU frame (encoder noise and zero offsets, sole compliance)"
    read_only: true
    validation:
      gt<>: [0.0]
  kinematic_rotation_std:
    type: double
    default_value: 2.0e-3
    description: "rad, std per axis of the sole orientation the encoders give in the IMU frame"
    read_only: true
    validation:
      gt<>: [0.0]
  # leg odometry while the IMU is stale (issue 18: a frozen IMU's repeated reading says nothing)
  kinematic_velocity_std:
    type: double
    default_value: 1.0e-2
    description: "m/s, std per axis of the IMU's velocity the leg kinematics give (the stance soles at rest, the joint rates through the forward kinematics), the filter's velocity measurement while the IMU is stale"
    read_only: true
    validation:
      gt<>: [0.0]
  imu_stale_accel_noise_density:
    type: double
    default_value: 2.0
    description: "m/s^2/sqrt(Hz), the acceleration's noise density while the IMU is stale: the filter then predicts no acceleration (a robot at rest) and the rate from the stance soles, and this lets the leg odometry carry the velocity (2 m/s^2/sqrt(Hz) is 63 m/s^2 per 1 kHz sample: the prediction is hardly trusted)"
    read_only: true
    validation:
      gt<>: [0.0]
  # initial uncertainty
  initial_position_std:
    type: double
    default_value: 1.0e-3
    description: "m, std of the start position"
    read_only: true
    validation:
      gt<>: [0.0]
  initial_velocity_std:
    type: double
    default_value: 0.05
    description: "m/s, std of the start velocity (the robot may still sway in its joint hold)"
    read_only: true
    validation:
      gt<>: [0.0]
  initial_tilt_std:
    type: double
    default_value: 1.0e-3
    description: "rad, std of the start roll and pitch (from the soles flat on level ground)"
    read_only: true
    validation:
      gt<>: [0.0]
  initial_yaw_std:
    type: double
    default_value: 1.0e-3
    description: "rad, std of the given start heading"
    read_only: true
    validation:
      gt<>: [0.0]
  # contacts: the ankle F/T normal force (sensor z: the foot pushing the leg up), with hysteresis
  contact_on_force:
    type: double
    default_value: 80.0
    description: "N, a swing foot touches down above this (10% of the robot's weight; the F/T offsets are a few N)"
    read_only: true
    validation:
      gt<>: [0.0]
  contact_off_force:
    type: double
    default_value: 40.0
    description: "N, a stance foot lifts off below this (below contact_on_force)"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  # the start: the robot at rest on both flat feet
  start_gravity_tolerance:
    type: double
    default_value: 0.05
    description: "the IMU's specific force must be within this fraction of g (at rest)"
    read_only: true
    validation:
      gt<>: [0.0]
  start_sole_mismatch:
    type: double
    default_value: 0.02
    description: "rad, the two soles' kinematic orientations must agree within this (both flat on the ground)"
    read_only: true
    validation:
      gt<>: [0.0]

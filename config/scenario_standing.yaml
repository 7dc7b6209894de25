# The humanoid alone on flat ground, no box: for sensor checks and the physics benchmark.
# Robot pelvis origin at (0, 0), yaw 0, NOMINAL_STANCE (escher_core/model/postures.py).
name: standing
robot:
  base_xy: [0.0, 0.0]
  base_yaw: 0.0
  initial_posture: nominal_stance
  hold_posture: nominal_stance
  foot_ground_mu: 1.0
box: null
# what the hardware stand-in publishes: config/sensors_realistic.yaml (ideal: the simulator's
# own readings with the noise below)
sensors: realistic
noise:
  seed: 7
  imu_accel_std: 0.02
  imu_gyro_std: 0.002
  imu_accel_bias: [0.01, -0.01, 0.02]
  imu_gyro_bias: [0.0005, -0.0005, 0.0002]
  ft_force_std: 0.2
  ft_torque_std: 0.01

# The thesis 4.4 CoM shift: ESCHER leans on a table with its right palm and moves its CoM 0.3 m
# forward (tests/core/control/test_sim_loop.py, test_com_moves_0_3_m_forward_leaning_on_the_table).
#
# Geometry (world frame: x forward from the robot, y left, z up; ground plane z = 0):
# - Robot: soles at the NOMINAL_STANCE place of scenario_box (sole centres at x = 0.03 m,
#   y = +-0.10 m; toes at x = 0.14 m), crouched in HAND_ON_TABLE (escher_core/model/postures.py):
#   the pelvis origin is then at (-0.0872, -0.0335) m (base_xy below), 0.73 m up, yaw 0; the CoM
#   at (0.042, 0.0, 0.76) m.
# - Table: 0.6 m deep (x), 0.5 m wide (y), 0.72 m tall (desk height), centre (0.84, -0.11, 0.36):
#   the near face at x = 0.54 m (0.40 m in front of the toes), the top at z = 0.72 m.
# - The right palm in HAND_ON_TABLE lands at (0.66, -0.11, 0.72), palm frame parallel to the
#   world (z up): 0.12 m in from the near edge, 0.25 m from either side edge. The palm is 0.52 m
#   in front of the toes, so with the CoM 0.30 m forward (x = 0.342 m, 0.20 m beyond the toes)
#   the static moment about the toe line needs a vertical palm force of
#   77 kg * 9.81 m/s^2 * 0.202 m / 0.52 m = 293 N (tools/com_shift_feasibility.py).
# - During the shift the CoM also rises about 0.13 m (knees 1.72 -> about 0.7 rad), so the right
#   shoulder ends over the palm with the arm nearly straight: the load then passes along the arm,
#   and every joint torque the end posture needs is inside the URDF limits (the tool's static check).
# - No other part of the robot touches the table: the knees stay behind its near face.
# - Friction: palm pad / table top mu_s = 0.5, mu_k = 0.4 (as scenario_box); foot sole / ground
#   mu = 1.0.
name: table
robot:
  base_xy: [-0.0872, -0.0335]
  base_yaw: 0.0
  initial_posture: hand_on_table
  hold_posture: hand_on_table
  foot_ground_mu: 1.0
box:
  size: [0.6, 0.5, 0.72]
  position: [0.84, -0.11, 0.36]
  yaw: 0.0
  mu_s: 0.5
  mu_k: 0.4
# what the hardware stand-in publishes: config/sensors_realistic.yaml (ideal: the simulator's
# own readings with the noise below)
sensors: realistic
noise:
  seed: 7
  imu_accel_std: 0.02        # m/s^2 per axis
  imu_gyro_std: 0.002        # rad/s per axis
  imu_accel_bias: [0.01, -0.01, 0.02]
  imu_gyro_bias: [0.0005, -0.0005, 0.0002]
  ft_force_std: 0.2          # N per axis (ATI Mini-58 class)
  ft_torque_std: 0.01        # N*m per axis

# The thesis 5.4.1 scene: ESCHER stands behind a 1.2 m box and puts its right palm on the top.
#
# Geometry (world frame: x forward from the robot, y left, z up; ground plane z = 0):
# - Robot: pelvis origin at (0, 0) on the ground plane, yaw 0, standing in NOMINAL_STANCE
#   (escher_core/model/postures.py); the pelvis origin is then 0.984 m up, the right shoulder-pitch
#   axis at (0, -0.24, 1.46) m (the arm hangs at y = -0.30), the toes at x = 0.14 m.
# - Box: 0.6 m deep (x), 0.8 m wide (y), 1.2 m tall, centre (0.60, -0.30, 0.60): the near face is
#   at x = 0.30 m (0.16 m in front of the toes), the top at z = 1.20 m, centred on the right arm.
# - The right palm in HAND_ON_BOX lands at (0.42, -0.30, 1.20), palm frame parallel to the world
#   (z up): 0.12 m in from the near edge, 0.40 m from either side edge, 0.50 m from the shoulder
#   (the arm reaches 0.63 m), elbow bent, forearm and hand about horizontal; the hand can slide
#   +-0.3 m sideways (the thesis moves the hand laterally) and stay on the top.
# - The thesis places the robot "1.0 m behind" the box; with a 0.63 m arm that cannot be the
#   distance to the near face; here the near face is 0.30 m and the box centre 0.60 m in front of
#   the pelvis origin.
# - Friction: palm pad / box top mu_s = 0.5, mu_k = 0.4 (thesis 5.4.2: mu_s = 0.50 in Gazebo);
#   foot sole / ground mu = 1.0 (ESCHER's high-friction sole polymer).
name: box
robot:
  base_xy: [0.0, 0.0]
  base_yaw: 0.0
  initial_posture: nominal_stance
  hold_posture: nominal_stance
  foot_ground_mu: 1.0
box:
  size: [0.6, 0.8, 1.2]
  position: [0.60, -0.30, 0.60]
  yaw: 0.0
  mu_s: 0.5
  mu_k: 0.4
# what the hardware stand-in publishes: config/sensors_<name>.yaml. The box scene (the demo, the
# end-to-end estimate) keeps `ideal` (the simulator's own readings with the noise below) until the
# estimator meets the thesis window on `realistic` too: measured on realistic, seeds 1/7 gave
# mu_s 0.477 and 0.119-0.446 for 0.5 (a false maximum from 0.1-0.2 N of observer error per
# measurement, the tare's reference off by the controller's 0.26 N tracking error), and seed 3 a
# slip-safeguard trip while loading the hand (docs/usage.md). `escher demo --sensors realistic`.
sensors: ideal
noise:
  seed: 7
  imu_accel_std: 0.02        # m/s^2 per axis
  imu_gyro_std: 0.002        # rad/s per axis
  imu_accel_bias: [0.01, -0.01, 0.02]
  imu_gyro_bias: [0.0005, -0.0005, 0.0002]
  ft_force_std: 0.2          # N per axis (ATI Mini-58 class)
  ft_torque_std: 0.01        # N*m per axis

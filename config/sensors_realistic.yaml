# Sensor profile "realistic": what an ESCHER-class robot's hardware publishes
# (escher_core/sim/hardware; schema in profile.py). All noise is drawn from generators seeded by
# the scenario's noise.seed, so a run repeats exactly. Values are the datasheet figures of the
# sensor classes named; they are not ESCHER's own calibration sheets.
name: realistic

# Absolute joint encoders, 17-19 bit class (RLS AksIM-class magnetic / Renishaw-class optical
# absolute rotary encoders): 18 bit = 2.4e-5 rad per count, noise about one count peak to peak
# (std 0.5 count), a per-joint zero offset left after calibration of 2e-4 rad (0.011 deg) std.
encoders:
  bits: 18
  noise_counts: 0.5
  offset_std: 2.0e-4

# Joint velocity as a drive reports it: the backward difference of the quantised encoder position
# at the sample rate, through a first-order low-pass (torque-controlled humanoids filter it at
# tens of Hz; 50 Hz keeps the lag at 3 ms while one count per tick, 0.024 rad/s, averages down).
joint_velocity:
  cutoff_hz: 50.0

# Measured joint effort: ESCHER's legs are series elastic actuators whose torque comes from the
# spring deflection (and the arms' joint torque sensing); 0.5 N m white noise, about 0.3% of a
# leg joint's 150-200 N m range.
effort:
  std: 0.5

# Ankle 6-axis F/T, ATI Mini58-class (SI-1400-60 calibration: ranges Fxy 1400 N, Fz 3400 N,
# Txyz 60 N m; resolution about 1/4 N and 1/188 N m, taken as the per-sample noise std).
# Start-up offset per axis: what is left of the last tare (temperature, mounting preload), about
# 0.15% of full scale: 2 N and 0.1 N m std. Drift: a random walk of 0.02 N/sqrt(s) and
# 0.001 N m/sqrt(s), about 0.5 N and 0.025 N m of thermal zero drift over a 10-minute run.
force_torque:
  offset_force_std: 2.0
  offset_torque_std: 0.1
  drift_force: 0.02
  drift_torque: 0.001
  noise_force_std: 0.25
  noise_torque_std: 0.005

# Pelvis IMU, MicroStrain 3DM-GX5-25-class AHRS (datasheet: accelerometer noise density
# 100 ug/sqrt(Hz), initial bias +-0.002 g, bias instability 0.04 mg; gyroscope noise density
# 0.005 deg/s/sqrt(Hz), initial bias +-0.04 deg/s, bias instability 8 deg/h). The bias walks
# reach the bias instability in about 100 s (instability / sqrt(100 s)). At 1 kHz the per-sample
# noise is 0.031 m/s^2 and 0.0028 rad/s. The orientation comes from the IMU's own filter on its
# gyro and accelerometer (a Mahony complementary filter, ahrs.filters.Mahony): roll and pitch are
# held by gravity, yaw is not (no magnetometer: inside a ship's hull it is useless), so the yaw
# drifts with the gyro's z bias, about 2 deg/min at a 0.04 deg/s bias.
imu:
  accel_noise_density: 9.8e-4     # m/s^2/sqrt(Hz)
  gyro_noise_density: 8.7e-5      # rad/s/sqrt(Hz)
  accel_bias_std: 0.02            # m/s^2
  gyro_bias_std: 7.0e-4           # rad/s
  accel_bias_walk: 4.0e-5         # m/s^2/sqrt(s)
  gyro_bias_walk: 4.0e-6          # rad/s/sqrt(s)
  filter_kp: 1.0                  # 1/s
  filter_ki: 0.3                  # 1/s^2

# Model error: the simulated robot's links differ from the URDF the nodes use, as a built robot's
# differ from its CAD model (cables, fasteners, electronics): each link's mass by 3% std (its
# inertia scaled with it) and its centre of mass by 5 mm std per axis, seeded, drawn once.
model_error:
  mass_std: 0.03
  com_std: 0.005

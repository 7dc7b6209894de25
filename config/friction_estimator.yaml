# Friction estimator (thesis 5.4: eq. 5.3, 5.4, Algorithm 1): the one definition of its parameters
# (generate_parameter_library format, escher_core/params.py). SI units: s, N, Hz.
# The request's own fields (EstimateFriction.srv) come with each call; these are the node's.
friction_estimator:
  use_sim_time:
    type: bool
    default_value: true
    description: "run on /clock (the comms manager's sim time, or a replay's)"
  default_step_period:
    type: double
    default_value: 1.0
    description: "s, the step period of a request with step_period = 0"
    validation:
      gt<>: [0.0]
  default_hold_time:
    type: double
    default_value: 3.5
    description: "s the maximum must stay highest, for a request with a negative hold_time (thesis 5.4.3)"
    validation:
      gt_eq<>: [0.0]
  default_max_tangential_force:
    type: double
    default_value: 30.0
    description: "N, the F_T,d limit of a request with max_tangential_force = 0"
    validation:
      gt<>: [0.0]
  timeout:
    type: double
    default_value: 120.0
    description: "s of sim time Algorithm 1 may run"
    validation:
      gt<>: [0.0]
  ramp_down_time:
    type: double
    default_value: 1.0
    description: "s over which F_T,d is brought back to 0 after Algorithm 1"
    validation:
      gt_eq<>: [0.0]
  force_cutoff_hz:
    type: double
    default_value: 5.0
    description: "Hz, low-pass of the ankle forces (0 = unfiltered)"
    validation:
      gt_eq<>: [0.0]
  dt:
    type: double
    default_value: 0.001
    description: "s, the sensor tick period"
    validation:
      gt<>: [0.0]
  imu_weight:
    type: double
    default_value: -1.0
    description: "the IMU's weight in the CoG-acceleration fusion: -1 = measured in the calibration second (minimum variance), 0.5 = the thesis's equal fusion, any value in [0, 1] fixes it"
    read_only: true
    validation:
      bounds<>: [-1.0, 1.0]
  orientation_source:
    type: string
    default_value: estimate
    description: "whose orientation turns the IMU's specific force into the world in eq. 5.3: estimate = the base estimate (pelvis/odom) with the IMU mounting, imu = the IMU's own filter (the thesis's; its yaw drifts, its tilt is off on a swaying robot)"
    read_only: true
    validation:
      one_of<>: [[estimate, imu]]
  force_tare:
    type: bool
    default_value: true
    description: "tare the eq. 5.3 hand force in the calibration second against its setpoint [0, 0, F_N,d]: removes the ankle F/T offsets and the model's mass error (escher_core/friction/tare.py)"
    read_only: true
  imu_crossover_hz:
    type: double
    default_value: 0.0
    description: "Hz: below it the CoG acceleration of eq. 5.3 follows the IMU, whose specific force is turned by the same orientation as the ankle forces (a tilt error of the base estimate cancels); above it the fusion (imu_weight). 0 = the fusion alone (the thesis's, the default: 0.3 Hz measured worse, docs/usage.md)"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  progress_rate:
    type: double
    default_value: 50.0
    description: "Hz of sim time of the progress messages"
    validation:
      gt<>: [0.0]
  controller_node:
    type: string
    default_value: momentum_controller
    description: "the controller whose friction.<hand> parameter the run sets (a node name, relative)"
    read_only: true
    validation:
      not_empty<>: []
  probe_friction:
    type: double
    default_value: 2.0
    description: "the hand's mu in the controller while probing: the controller must be allowed past the surface's cone to find it (thesis 5.4); the estimate replaces it"
    validation:
      gt<>: [0.0]
  sensor_timeout:
    type: double
    default_value: 10.0
    description: "s of wall time without a sensor tick before a run is aborted"
    validation:
      gt<>: [0.0]
  tick_horizon:
    type: double
    default_value: 2.0
    description: "s of sim time an incomplete tick waits for its missing messages (a sample DDS lost is resent by reliable repair) before it is given up"
    read_only: true
    validation:
      gt<>: [0.0]
  default_ramp_rate:
    type: double
    default_value: 8.0
    description: "N/s, the fast method's ramp of F_T,d for a request with ramp_rate = 0 (escher_core/estimation/fast.py): 15 N x 0.9 is reached 1.7 s after the calibration"
    validation:
      gt<>: [0.0]
  contact_loss_fraction:
    type: double
    default_value: 0.5
    description: "a running estimate aborts (CONTACT_LOST) once the hand's normal force it observes stays below this fraction of F_N,d for contact_loss_time (issue 18: the surface moved or removed under the hand while the slip safeguard is suspended)"
    validation:
      bounds<>: [0.0, 1.0]
  contact_loss_time:
    type: double
    default_value: 0.05
    description: "s of sim time the observed normal force must stay below contact_loss_fraction x F_N,d before the estimate aborts"
    validation:
      gt<>: [0.0]
  fast_calibration_time:
    type: double
    default_value: 0.5
    description: "s at F_T,d = 0 before the fast method's ramp: the observer's calibration (IMU bias, tare) and the fast method's noise window (steps keeps 1 s)"
    validation:
      gt<>: [0.0]
  fast_force_cutoff_hz:
    type: double
    default_value: 30.0
    description: "Hz, the ankle forces' low-pass while the fast method runs (its break is read per tick: a 5 Hz filter lags a ramp of 8 N/s by 0.25 N); 0 = force_cutoff_hz"
    validation:
      gt_eq<>: [0.0]
  surface_memory:
    type: string
    default_value: ""
    description: "the surface memory's SQLite file (escher_core/friction/surfaces.py; escher surfaces list/forget); empty = the user's data directory, $XDG_DATA_HOME/escher/surfaces.sqlite"
    read_only: true
  confirm_sigmas:
    type: double
    default_value: 2.0
    description: "a request for a known surface (surface_id) confirms it: ramp to ((1 - confirm_margin) x stored mu_s - confirm_sigmas x its sigma) x F_N,d and hold; no slip: confirmed, slip: a full fast estimation follows"
    validation:
      gt_eq<>: [0.0]
  confirm_margin:
    type: double
    default_value: 0.03
    description: "fraction of the stored mu_s the confirmation stays below besides its sigmas: the fast method's bias beyond its sigma (+1.1 to +2.3 % on ESCHER's box, 2026-12-25), so that an unchanged surface is confirmed; a surface more slippery by more than this is re-estimated"
    validation:
      bounds<>: [0.0, 0.5]
  confirm_ramp_rate:
    type: double
    default_value: 40.0
    description: "N/s, the confirmation's ramp (15 N x 0.9 in 0.34 s)"
    validation:
      gt<>: [0.0]
  confirm_calibration_time:
    type: double
    default_value: 0.2
    description: "s, the confirmation's calibration (IMU bias, tare) at F_T,d = 0"
    validation:
      gt<>: [0.0]
  confirm_hold_time:
    type: double
    default_value: 0.3
    description: "s the confirmation holds its ceiling without slip"
    validation:
      gt<>: [0.0]

# Progress and result of one friction estimation run (thesis Algorithm 1 or the fast method).
# All forces in N, in the hand contact frame (z = surface normal, x-y tangential).
uint8 RUNNING=0
uint8 SUCCEEDED=1
uint8 ABORTED=2
# why a request or a run ended as it did (the `code` here and in EstimateFriction's response;
# escher_core.friction.lifecycle.RunCode has the same values)
uint8 OK=0                 # accepted, running or succeeded
uint8 INVALID_REQUEST=1    # a request value is not accepted (the message says which and what is)
uint8 NOT_IN_CONTACT=2     # the hand is not in contact in multi_contact (at the request or the start tick)
uint8 BUSY=3               # an estimation is already running
uint8 START_TIME_PAST=4    # the requested start tick is older than the newest sensor tick
uint8 CONTACT_LOST=5       # the motion manager left the hand's contact during the run
uint8 NO_SLIP=6            # Algorithm 1 ended without a slip (timeout or max_tangential_force)
uint8 NO_SENSOR_DATA=7     # no sensor tick for sensor_timeout s (the simulation or replay stopped)
uint8 INTAKE_FAILED=8      # the sensor intake stopped on an error
uint8 CANCELLED=9          # ended by ~/cancel (Ctrl-C in escher estimate): F_T,d was ramped back to 0 first
std_msgs/Header header
string hand            # the hand contact: "left_hand" or "right_hand"
uint8 state            # RUNNING, SUCCEEDED or ABORTED (a cancelled run: ABORTED with code CANCELLED)
uint8 code             # OK, or why it was aborted
float64 f_t_desired    # current tangential setpoint F_T,d
float64 f_n_desired    # normal setpoint F_N,d
float64 f_t            # measured tangential force F_T,m (eq. 5.3)
float64 f_n            # measured normal force F_N,m (eq. 5.3)
float64 mu             # running ratio F_T,m / F_N,m
float64 mu_s           # estimate so far: F_T,max / F_N at the max (eq. 5.4)
float64 f_t_max        # running maximum of F_T,m
float64 f_n_at_max     # F_N,m at the running maximum
float64 t_max          # time of the maximum since the start, s
float64 elapsed        # time since the start, s
bool slip_detected
string phase           # "calibrating", "estimating", "releasing", "ramp_down", "done", "aborted"
string message
uint32 ticks           # sensor ticks the run has used so far
uint32 dropped_ticks   # sensor ticks given up incomplete (a sensor message missing) since the start
# the request, so that a recorded run can be re-estimated offline (escher bag estimate)
float64 start_time     # s, sim time of the run's first sensor tick
float64 step           # k, N
float64 step_period    # s
float64 hold_time      # s
float64 max_tangential_force   # N
string direction
float64 fine_step              # N, 0 = one pass (thesis Algorithm 1); else the coarse-to-fine second pass
# the CoG-acceleration fusion of eq. 5.3 (thesis 5.4.1), so that a recorded run is re-estimated alike
float64 imu_weight_setting     # the estimator's imu_weight parameter: -1 = measured in the calibration, else fixed in [0, 1]
float64[3] imu_weight          # the IMU's weight per world axis in use (0.5, the thesis's, until a measurement ends)
# how eq. 5.3 used the sensors (escher_core.friction.observer; a field's zero is what a bag
# recorded before it did, so that it re-estimates alike)
uint8 ORIENTATION_IMU=0        # the specific force turned into the world by the IMU's own orientation
uint8 ORIENTATION_ESTIMATE=1   # by the base estimate's (pelvis/odom) and the IMU mounting
uint8 orientation_source
bool force_tare                # the hand force tared in the calibration second against its setpoint
float64 imu_crossover_hz       # Hz: below it the CoG acceleration follows the IMU; 0 = the fusion alone
# the estimation method (a field's zero is what a bag recorded before it did: "" = steps)
string method                  # "steps" (Algorithm 1) or "fast"
float64 ramp_rate              # N/s, the fast method's ramp
float64 conservative_sigmas    # the controller gets mu_s - conservative_sigmas x mu_s_sigma
string surface_id              # the surface's name in the surface memory ("": none)
float64 mu_s_sigma             # standard deviation of mu_s (nan while unknown / for steps)
float64 mu_k_estimate          # kinetic coefficient from the sliding phase (nan while unknown)
float64 mu_k_sigma             # its standard error
float64 fast_force_cutoff_hz   # Hz, the fast method's F/T low-pass (0: the observer's force_cutoff_hz)
float64 calibration_time       # s at F_T,d = 0 before the method starts (0 in older bags: the steps' 1 s)
# a confirmation of a remembered surface (surface memory), so that a recorded one re-estimates alike
# (stored_mu_s nan: the run confirms nothing; 0 in bags recorded before these fields)
float64 stored_mu_s            # the surface memory's mu_s the run confirms
float64 stored_mu_s_sigma
float64 stored_mu_k
float64 stored_mu_k_sigma
float64 confirm_sigmas         # the confirmation ramps to ((1 - confirm_margin) stored_mu_s - confirm_sigmas x stored_mu_s_sigma) F_N,d
float64 confirm_margin         # fraction of stored_mu_s
float64 confirm_ramp_rate      # N/s
float64 confirm_calibration_time   # s
float64 confirm_hold_time      # s

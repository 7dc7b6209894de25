# Sensor profile "ideal": the simulator's own readings, as before this profile existed (regression).
# No section: joint states exact, ankle F/T and IMU as escher_core/sim/sensors.py gives them (with
# the scenario's `noise:` section), the IMU orientation the true one, the nominal URDF simulated.
# Schema: escher_core/sim/hardware/profile.py.
name: ideal

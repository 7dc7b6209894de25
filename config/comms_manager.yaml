# Comms manager (thesis 3.2.2: the hardware stand-in, a PyBullet world): the one definition of
# its parameters (generate_parameter_library format, escher_core/params.py). It owns time.
comms_manager:
  use_sim_time:
    type: bool
    default_value: false
    description: "the comms manager publishes /clock; it runs on the wall clock"
  scenario:
    type: string
    default_value: box
    description: "config/scenario_<name>.yaml: box, standing, table"
    read_only: true
    validation:
      not_empty<>: []
  sensors:
    type: string
    default_value: ""
    description: "sensor profile, config/sensors_<name>.yaml (ideal, realistic); empty = the scenario's `sensors:`"
    read_only: true
  sensor_seed:
    type: int
    default_value: -1
    description: "seed of the sensor noise and the model error (one stream per sensor); -1 = the scenario's noise.seed"
    read_only: true
    validation:
      gt_eq<>: [-1]
  gui:
    type: bool
    default_value: false
    description: "a PyBullet window (else DIRECT)"
    read_only: true
  physics_rate:
    type: double
    default_value: 1000.0
    description: "Hz of physics steps"
    read_only: true
    validation:
      gt<>: [0.0]
  control_rate:
    type: double
    default_value: 1000.0
    description: "Hz; the sensors are published, and commands answered, at this rate (at most physics_rate)"
    read_only: true
    validation:
      gt<>: [0.0]
  lockstep:
    type: bool
    default_value: true
    description: "the step from tick k to k+1 waits for the controller's command stamped with tick k-1 (one control period of latency); false = free-running real time"
    read_only: true
  command_timeout:
    type: double
    default_value: 1.0
    description: "s of wall time without a command before a controller whose command publisher has gone is dropped (joint hold); one still matched is waited for 30 times as long"
    read_only: true
    validation:
      gt<>: [0.0]
  fault_patience:
    type: double
    default_value: 0.2
    description: "s of wall time the lockstep waits for the command answering a tick whose sensor messages (or the next tick's) an injected fault dropped: the answer may never come, and the last applied command then drives the step (issue 18)"
    read_only: true
    validation:
      gt<>: [0.0]
  joint_hold:
    type: bool
    default_value: false
    description: "force stand-prep joint hold at start (the set_joint_hold service changes it)"
    read_only: true
  solver_iterations:
    type: int
    default_value: 100
    description: "PyBullet solver iterations (0 = PyBullet's default); 100 holds the stick limit to 0.04%, 200 to 0.02% at half the speed"
    read_only: true
    validation:
      gt_eq<>: [0]
  box_mu_s:
    type: double
    default_value: 0.0
    description: "> 0 overrides the scenario box's static friction"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  box_mu_k:
    type: double
    default_value: 0.0
    description: "> 0 overrides the scenario box's kinetic friction"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  robot_x_offset:
    type: double
    default_value: 0.0
    description: "m added to the scenario's robot x (e.g. -1.0 starts 1 m further back from the box: escher demo --walk-in)"
    read_only: true
    validation:
      bounds<>: [-10.0, 10.0]
  duration:
    type: double
    default_value: 0.0
    description: "s of sim time to run; 0 runs until shutdown"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  ground_truth_rate:
    type: double
    default_value: 100.0
    description: "Hz of the ground_truth topics (true base odometry, palm wrenches, slip, CoM; at most control_rate)"
    read_only: true
    validation:
      gt<>: [0.0]
  service_rate:
    type: double
    default_value: 50.0
    description: "Hz of sim time at which services are served"
    read_only: true
    validation:
      gt<>: [0.0]
  clock_rate:
    type: double
    default_value: 100.0
    description: "Hz of sim time of /clock (at most control_rate): every node's ROS time then has this resolution; all sensor stamps are the control ticks"
    read_only: true
    validation:
      gt<>: [0.0]

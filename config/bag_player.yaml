# Bag player (replays a ROS 2 MCAP bag with /clock): the one definition of its parameters
# (generate_parameter_library format, escher_core/params.py).
bag_player:
  use_sim_time:
    type: bool
    default_value: false
    description: "the player publishes /clock from the bag; it runs on the wall clock"
  bag:
    type: string
    default_value: ""
    description: "rosbag2 directory or .mcap file (required)"
    read_only: true
  rate:
    type: double
    default_value: 1.0
    description: "playback speed factor (2.0 = twice as fast)"
    read_only: true
    validation:
      gt<>: [0.0]
  start_offset:
    type: double
    default_value: 0.0
    description: "s: start this long after the bag's first message"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  duration:
    type: double
    default_value: 0.0
    description: "s of bag time to play; 0 = to the end"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  topics:
    type: string_array
    default_value: []
    description: "topic names or fnmatch patterns to play; empty = all"
    read_only: true
  loop:
    type: bool
    default_value: false
    description: "start again at the end (/clock jumps back)"
    read_only: true
  start_paused:
    type: bool
    default_value: false
    description: "wait for ~/resume (std_srvs/Trigger) before the first message; ~/pause pauses again"
    read_only: true
  delay:
    type: double
    default_value: 0.5
    description: "s of wall time after start-up (discovery) before playing"
    read_only: true
    validation:
      gt_eq<>: [0.0]
  wait_for_subscribers:
    type: bool
    default_value: false
    description: "before the first message, wait until every played topic has a matched subscriber"
    read_only: true
  publish_clock:
    type: bool
    default_value: true
    description: "publish /clock from the log times (a recorded /clock is then not replayed)"
    read_only: true
  clock_period:
    type: double
    default_value: 0.01
    description: "s of wall time between two /clock messages while waiting"
    read_only: true
    validation:
      gt<>: [0.0]
  exit_when_done:
    type: bool
    default_value: true
    description: "exit 0 after the last message (when not looping)"
    read_only: true
  qos_depth:
    type: int
    default_value: 10000
    description: "keep-last depth of the replayed volatile topics (10 s at 1 kHz)"
    read_only: true
    validation:
      gt_eq<>: [1]
  ack_timeout:
    type: double
    default_value: 30.0
    description: "s of wall time at the end to wait for reliable subscribers to take every message"
    read_only: true
    validation:
      gt_eq<>: [0.0]

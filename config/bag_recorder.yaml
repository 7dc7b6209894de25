# Bag recorder (ROS 2 MCAP bags): the one definition of its parameters
# (generate_parameter_library format, escher_core/params.py).
bag_recorder:
  use_sim_time:
    type: bool
    default_value: false
    description: "receipt times on /clock (escher launch --record sets it true)"
  topics:
    type: string_array
    default_value: []
    description: "topic names or fnmatch patterns ('/ground_truth/*'); empty = the graph's run topics (escher_core.topics.RECORDED). A topic is subscribed as soon as a publisher of it appears"
    read_only: true
  output:
    type: string
    default_value: ""
    description: "the bag directory to create (must not exist); empty = escher_<UTC time>"
    read_only: true
  depth:
    type: int
    default_value: 10000
    description: "keep-last history of each subscription, so that a slow writer never drops a message"
    read_only: true
    validation:
      gt_eq<>: [1]
  discovery_period:
    type: double
    default_value: 0.2
    description: "s of wall time between two topic discoveries"
    read_only: true
    validation:
      gt<>: [0.0]
  log_time:
    type: string
    default_value: receive
    description: "receive = this node's ROS clock at receipt (the rosbag2 convention); header = the message's header.stamp for types that start with a std_msgs/Header (deterministic in lockstep), receipt time for the others"
    read_only: true
    validation:
      one_of<>: [[receive, header]]

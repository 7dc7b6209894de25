# robot_state_publisher: the robot model and its frames on the wire (/robot_description, /tf_static,
# /tf), as ROS 2's robot_state_publisher gives them. The one definition of its parameters
# (generate_parameter_library format, escher_core/params.py).
robot_state_publisher:
  use_sim_time:
    type: bool
    default_value: true
    description: "the publish timer runs on /clock (the comms manager's sim time)"
  publish_frequency:
    type: double
    default_value: 100.0
    description: "Hz of sim time: /tf of the joints and the base at most this often (the sensors come at 1 kHz); each /tf is stamped with the joint state it is computed from"
    read_only: true
    validation:
      gt<>: [0.0]
  urdf:
    type: string
    default_value: "escher.urdf"
    description: "the URDF: a file of robot_description/ (the package data) or a path; published on /robot_description (latched), its fixed joints on /tf_static"
    read_only: true
    validation:
      not_empty<>: []

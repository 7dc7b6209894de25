# live_view: the robot in 3D in a web page on this machine (viser), from the graph's topics:
# robot_description, joint_states, pelvis/odom (the base estimate), the controller's status (contact
# forces, friction, CoM, DCM) and the support region. The one definition of its parameters
# (generate_parameter_library format, escher_core/params.py).
live_view:
  use_sim_time:
    type: bool
    default_value: false
    description: "the redraw timer runs on the wall clock, so the page answers while the sim is paused"
  host:
    type: string
    default_value: "127.0.0.1"
    description: "address the page is served on (localhost only by default)"
    read_only: true
    validation:
      not_empty<>: []
  port:
    type: int
    default_value: 8080
    description: "TCP port of the page, http://HOST:PORT (a port in use: the next free one, logged)"
    read_only: true
    validation:
      bounds<>: [1024, 65535]
  rate:
    type: double
    default_value: 20.0
    description: "Hz of wall time: the page is redrawn from the newest messages at most this often"
    read_only: true
    validation:
      gt<>: [0.0]

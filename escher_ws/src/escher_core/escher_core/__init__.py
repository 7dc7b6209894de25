"""escher_core: the robot model, simulation world, control, estimation, state machines and bag I/O.

Plain Python: this package never imports rclpy, so everything here runs live in a node,
offline over a bag, and in a unit test.
"""

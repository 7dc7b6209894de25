"""The state_estimator node (issue 15): the floating-base estimate from the robot's own sensors."""

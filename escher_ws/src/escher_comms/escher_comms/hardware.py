"""The hardware stand-in that the comms manager drives, without ROS: the simulated ESCHER of a
scenario (escher_core.sim).

The simulator belongs to the hardware side: outside escher_core.sim only the comms manager's
package, the three-link world and the tests import it (tests/core/sim/test_boundary.py). The tools
that time or drive the simulator itself (tools/bench_physics.py, tools/bench_controller.py,
tools/bench_lockstep.py) take it from here, as the comms manager does, and so does the offline
measure of the state estimator on the stand-in's sensors (tools/state_estimation_accuracy.py:
`evaluation`).
"""
from escher_core.sim.hardware import HardwareStandIn, available_profiles, hardware_world, load_profile
from escher_core.sim.hardware import evaluation
from escher_core.sim.scenario import Scenario, load_scenario
from escher_core.sim.world import EscherWorld, SimState

__all__ = ["EscherWorld", "HardwareStandIn", "Scenario", "SimState", "available_profiles", "evaluation",
           "hardware_world", "load_profile", "load_scenario"]

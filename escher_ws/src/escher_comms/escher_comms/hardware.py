"""The hardware stand-in that the comms manager drives, without ROS: the simulated ESCHER of a
scenario (escher_core.sim).

The simulator belongs to the hardware side: outside escher_core.sim only the comms manager's
package, the three-link world and the tests import it (tests/core/sim/test_boundary.py). The tools
that time or drive the simulator itself (tools/bench_physics.py, tools/bench_controller.py,
tools/bench_lockstep.py) take it from here, as the comms manager does.
"""
from escher_core.sim.scenario import Scenario, load_scenario
from escher_core.sim.world import EscherWorld, SimState

__all__ = ["EscherWorld", "Scenario", "SimState", "load_scenario"]

"""Every node refuses a bad parameter the same way (escher_ros.parameters, escher_ros.node_main):
exit status 2 and one line naming the parameter and what it accepts, nothing started; the values
given at start are checked against config/<node>.yaml before anything else runs."""
from __future__ import annotations

import subprocess
import sys

import pytest

from escher_core import paths
from tests.graph.support import domain, ros_env

pytestmark = pytest.mark.dds
SAMPLE = paths.repo_root() / "bags" / "escher_k2_estimate.mcap"


@pytest.mark.parametrize("module,params,says", [
    ("escher_comms.comms_manager", ["physics_rate:=-1.0"], "physics_rate = -1.0 is not accepted: it must be a finite number > 0.0"),
    ("escher_comms.comms_manager", ["control_rate:=2000.0"], "control_rate <= physics_rate"),
    ("escher_comms.comms_manager", ["lockstep:=maybe"], "lockstep = 'maybe' is not accepted: it must be true or false"),
    ("escher_control.momentum_controller", ["friction.right_hand:=abc"],
     "friction.right_hand = 'abc' is not accepted: it must be a finite number >= 0.0 and < 10.0"),
    ("escher_control.momentum_controller", ["weights.contact:=-1.0"],
     "weights.contact = -1.0 is not accepted: it must be a finite number >= 0.0"),
    ("escher_control.momentum_controller", ["posture:=crouch"], "posture = 'crouch' is not accepted: it must be one of"),
    ("escher_motion.motion_manager", ["slip_velocity_threshold:=-0.1"], "slip_velocity_threshold = -0.1 is not accepted"),
    ("escher_motion.motion_manager", ["urdf:=/nonexistent/escher.urdf"],
     "urdf = '/nonexistent/escher.urdf' is not accepted: robot URDF not found"),
    ("escher_motion.motion_manager", ["initial_behavior:=walk"], "initial_behavior cannot be 'walk'; accepted: stand_prep, idle"),
    ("escher_friction.friction_estimator", ["imu_weight:=1.5"], "imu_weight = 1.5 is not accepted: it must be a finite number in [-1.0, 1.0]"),
    ("escher_friction.friction_estimator", ["imu_weight:=-0.5"], "imu_weight = -0.5 is not accepted: it must be in [0, 1]"),
    ("escher_friction.friction_estimator", ["tick_horizon:=0.0"], "tick_horizon = 0.0 is not accepted"),
    ("escher_state.state_estimator", ["contact_on_force:=-1.0"], "contact_on_force = -1.0 is not accepted: it must be a finite number > 0.0"),
    ("escher_state.state_estimator", ["initial_xy:=[1.0]"], "initial_xy must be 2 finite numbers (m), got [1.0]"),
    ("escher_state.state_estimator", ["contact_off_force:=90.0"], "contact_off_force (90.0 N) must be below contact_on_force (80.0 N)"),
    ("escher_comms.comms_manager", ["sensors:=perfect"], "unknown sensor profile 'perfect'"),
    ("escher_bringup.bag_recorder", ["depth:=0"], "depth = 0 is not accepted: it must be an integer >= 1"),
    ("escher_bringup.bag_player", [f"bag:={SAMPLE}", "rate:=0.0"], "rate = 0.0 is not accepted: it must be a finite number > 0.0"),
    ("escher_bringup.bag_player", [], "parameter bag is empty"),
])
def test_a_bad_parameter_exits_2_saying_what_is_accepted(module, params, says, tmp_path):
    args = [arg for p in params for arg in ("-p", p)]
    out = subprocess.run([sys.executable, "-m", module, "--ros-args", *args], cwd=tmp_path, capture_output=True,
                         text=True, timeout=120, env=ros_env(domain("node_parameters")))
    assert out.returncode == 2, out.stdout[-2000:] + out.stderr[-2000:]
    node = module.rsplit(".", 1)[1]
    refusals = [line for line in out.stderr.splitlines() if line.startswith(f"{node}: ")]
    assert len(refusals) == 1 and says in refusals[0] and "Traceback" not in out.stderr, out.stderr
    assert not list(tmp_path.iterdir())                      # nothing made (no bag, no log)

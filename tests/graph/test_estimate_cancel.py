"""Cancelling a running estimation over DDS: the friction_estimator's ~/cancel service and Ctrl-C
in `escher estimate` both bring the tangential setpoint back to zero and end the run cancelled."""
from __future__ import annotations

import json
import signal
import subprocess
import sys

import numpy as np
import pytest
from escher_interfaces.msg import FrictionEstimate, HandWrenchSetpoint
from escher_interfaces.srv import EstimateFriction
from std_srvs.srv import Trigger

from escher_bringup.client import GraphClient
from escher_bringup.commands.launch import graph_nodes
from escher_bringup.graph import Graph
from escher_core import topics
from escher_core.model import names
from tests.graph.support import LOGS, domain, ros_env

pytestmark = [pytest.mark.dds, pytest.mark.slow]
HAND = names.hand("right")
AXIS = np.array(names.TANGENTIAL_AXES["y"])


@pytest.fixture(scope="module")
def in_contact():
    """The box scene's graph with the right palm loaded on the box (multi_contact), and a client."""
    d = domain("estimate_cancel")
    nodes = graph_nodes("box")
    nodes[0].params["command_timeout"] = 60.0   # a machine under load must not drop the controller
    with Graph(nodes, log_dir=LOGS / "estimate_cancel", env=ros_env(d)) as graph, \
            GraphClient("test_cancel", domain_id=d) as client:
        assert client.spin_until(lambda: client.motion_state is not None, 180), graph.dead()
        client.load_hand_on_box(15.0, hand=HAND)
        setpoints: list[HandWrenchSetpoint] = []
        client.node.create_subscription(HandWrenchSetpoint, topics.ESTIMATOR_HAND_WRENCH, setpoints.append, 1000)
        yield graph, client, setpoints


def estimating(client, after: int):
    """Progress past index `after` shows Algorithm 1 pushing (F_T,d > 0)."""
    return lambda: any(m.phase == "estimating" and m.f_t_desired > 0 for m in client.progress[after:])


def assert_ramped_to_zero(setpoints: list[HandWrenchSetpoint], since: int) -> None:
    pushed = [abs(np.array([s.wrench.force.x, s.wrench.force.y, s.wrench.force.z]) @ AXIS) for s in setpoints[since:]
              if s.weight > 0]
    assert max(pushed) > 0.4 and pushed[-1] == 0.0          # it was pushing; the last push is zero
    assert setpoints[-1].weight == 0.0                        # then the hand's setpoint is released


def test_the_cancel_service_ends_the_run_cancelled_with_the_setpoint_at_zero(in_contact):
    graph, client, setpoints = in_contact
    seen, sent = len(client.progress), len(setpoints)
    call = client.node.create_client(EstimateFriction, topics.ESTIMATE)
    assert call.wait_for_service(timeout_sec=30)
    future = call.call_async(EstimateFriction.Request(hand=HAND, normal_force=15.0, step=0.5, direction="y"))
    assert client.spin_until(estimating(client, seen), 120), graph.dead()
    assert client.call(Trigger, topics.CANCEL_ESTIMATE, Trigger.Request()).success
    assert client.spin_until(future.done, 120)
    response = future.result()
    assert (response.success, response.code) == (False, FrictionEstimate.CANCELLED), response.message
    assert response.message.startswith("cancelled")
    assert_ramped_to_zero(setpoints, sent)
    assert not client.call(Trigger, topics.CANCEL_ESTIMATE, Trigger.Request()).success   # nothing runs now
    assert client.motion_state.behavior == "multi_contact"


def test_ctrl_c_in_escher_estimate_cancels_and_says_so(in_contact):
    graph, client, setpoints = in_contact
    client.wait_sim(1.0)
    seen, sent = len(client.progress), len(setpoints)
    proc = subprocess.Popen([sys.executable, "-m", "escher_bringup.cli", "estimate", "--json", "--step", "0.5"],
                            env=ros_env(domain("estimate_cancel")), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    try:
        assert client.spin_until(estimating(client, seen), 120), graph.dead()
        proc.send_signal(signal.SIGINT)
        client.spin_until(lambda: proc.poll() is not None, 120)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err[-2000:]
    result = json.loads(out.strip().splitlines()[-1])
    assert result["cancelled"] and result["code"] == FrictionEstimate.CANCELLED and not result["success"]
    assert_ramped_to_zero(setpoints, sent)
    assert client.motion_state.behavior == "multi_contact"

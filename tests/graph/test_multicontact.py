"""Issue 5 over DDS with the real controller: multi-contact entered, used and left without a fall;
a contact signalled with the hand in mid-air trips the slip safeguard and the robot stays up."""
from __future__ import annotations

import numpy as np
import pytest
from geometry_msgs.msg import PointStamped, WrenchStamped

from escher_bringup.client import LATCHED, GraphClient
from escher_core import messages, topics
from escher_interfaces.msg import MotionState
from escher_bringup.graph import Graph, NodeSpec
from tests.graph.support import domain, ros_env

pytestmark = [pytest.mark.dds, pytest.mark.slow]
DOMAIN = domain("multicontact")


@pytest.fixture(scope="module")
def graph(tmp_path_factory):
    nodes = [NodeSpec(topics.COMMS_MANAGER, {"scenario": "box"}), NodeSpec(topics.STATE_ESTIMATOR),
             NodeSpec(topics.MOMENTUM_CONTROLLER), NodeSpec(topics.MOTION_MANAGER)]
    with Graph(nodes, log_dir=tmp_path_factory.mktemp("logs"), env=ros_env(DOMAIN)) as g, \
            GraphClient("test_multicontact", domain_id=DOMAIN) as client:
        com, palm = [], []
        client.node.create_subscription(PointStamped, topics.GROUND_TRUTH_COM, com.append, 100)
        client.node.create_subscription(WrenchStamped, topics.ground_truth_hand("right_hand", "wrench"),
                                        palm.append, 100)
        assert client.spin_until(lambda: client.motion_state is not None, 120), g.log(topics.MOTION_MANAGER)
        states = []
        client.node.create_subscription(MotionState, topics.MOTION_STATE, states.append, LATCHED)
        client.request_behavior("stand")
        client.wait_sim(1.0)
        client.request_behavior("stand_manipulate")
        client.wait_sim(1.0)
        yield g, client, com, palm, states


def t_of(msg) -> float:
    return messages.stamp_seconds(msg)


def test_contact_in_mid_air_trips_the_safeguard_and_the_robot_stays_up(graph):
    g, client, com, _, states = graph
    res = client.set_contact("right_hand", True, 15.0)     # the arm hangs at the side: nothing to touch
    assert res.success, res.message
    assert client.spin_until(lambda: client.motion_state.behavior == "multi_contact", 60)
    assert client.spin_until(lambda: client.motion_state.behavior == "stand_manipulate", 120)
    assert client.motion_state.code == MotionState.SLIP_DETECTED, client.motion_state.message
    client.wait_sim(2.0)
    assert client.motion_state.behavior == "stand_manipulate"
    assert com[-1].point.z > 0.9, "the robot fell"
    assert not g.dead()


def test_multi_contact_on_the_box_loads_the_hand_slowly_and_leaves_safely(graph):
    g, client, com, palm, states = graph
    client.hand_to_box()
    client.wait_sim(1.0)
    states.clear()
    res = client.set_contact("right_hand", True, 15.0)
    assert res.success, res.message
    assert client.spin_until(lambda: client.motion_state.behavior == "multi_contact", 60)
    t_start = client.sim_time
    client.wait_sim(3.0)
    # loaded to 15 N, measured in the simulator (ground truth is for tests)
    recent = [m.wrench.force.z for m in palm if t_of(m) > client.sim_time - 0.5]
    assert np.mean(recent) == pytest.approx(15.0, abs=1.0)
    # the hand's loading ramp took at least 1 s: its weight was below 1 for >= 1 s after entry
    ramp = [t_of(s) for s in states if s.behavior == "multi_contact" and s.contact_weights
            and 0.0 < max(s.contact_weights) < 0.999]
    assert ramp and max(ramp) - t_start >= 1.0 - 0.05
    res = client.set_behavior("stand_manipulate")     # leave: deload, then drop the contact
    assert res.success, res.message
    assert client.spin_until(lambda: client.motion_state.behavior == "stand_manipulate", 120)
    client.wait_sim(1.5)
    assert all(s.behavior != "fall" for s in states)
    assert com[-1].point.z > 0.9
    assert not g.dead()

"""The friction_estimator node over DDS: bad requests are refused with the reason and change nothing;
it reads sensor topics only."""
from __future__ import annotations

import math

import pytest
from escher_interfaces.msg import FrictionEstimate
from escher_interfaces.srv import EstimateFriction
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from escher_bringup.commands.launch import start_pose
from escher_core import messages, topics
from tests.graph.support import NodeProcess, Probe, domain

pytestmark = pytest.mark.dds
DOMAIN = domain("friction_estimator")
INVALID, NOT_IN_CONTACT = FrictionEstimate.INVALID_REQUEST, FrictionEstimate.NOT_IN_CONTACT


@pytest.fixture(scope="module")
def graph():
    with NodeProcess("escher_comms.comms_manager", DOMAIN, {"scenario": "box"}) as comms, \
            NodeProcess("escher_state.state_estimator", DOMAIN, start_pose("box")), \
            NodeProcess("escher_motion.motion_manager", DOMAIN) as motion, \
            NodeProcess("escher_friction.friction_estimator", DOMAIN) as estimator:
        with Probe(DOMAIN) as probe:
            joints = []
            probe.node.create_subscription(JointState, topics.JOINT_STATES, joints.append, 10)
            assert probe.spin_until(lambda: len(joints) > 10, 60), comms.output()
            client = probe.node.create_client(EstimateFriction, topics.ESTIMATE)
            assert client.wait_for_service(timeout_sec=60), estimator.output()
            yield probe, estimator, joints, motion


def request(**fields):
    base = dict(hand="right_hand", normal_force=15.0, step=0.5, step_period=1.0, hold_time=3.5,
                max_tangential_force=30.0, direction="y")
    base.update(fields)
    return EstimateFriction.Request(**base)


@pytest.mark.parametrize("fields,code,reason", [
    ({"normal_force": 0.0}, INVALID, "normal_force"),
    ({"normal_force": -5.0}, INVALID, "normal_force"),
    ({"normal_force": math.nan}, INVALID, "normal_force"),
    ({"step": 0.0}, INVALID, "step"),
    ({"step": -0.5}, INVALID, "step"),
    ({"step": math.inf}, INVALID, "step"),
    ({"hand": "third"}, INVALID, "accepted: left_hand, right_hand"),
    ({"hand": "right"}, INVALID, "accepted: left_hand, right_hand"),   # one spelling: the contact name
    ({"direction": "up"}, INVALID, "direction"),
    ({"hold_time": math.nan}, INVALID, "hold_time"),
    ({"start_time": math.nan}, INVALID, "start_time"),
    ({"start_time": -1.0}, INVALID, "start_time"),
    ({"start_time": 1e-3}, FrictionEstimate.START_TIME_PAST, "start_time"),   # the sim is seconds in
    ({"fine_step": 0.5}, INVALID, "fine_step"),        # must be smaller than step (0.5)
    ({"fine_step": -0.1}, INVALID, "fine_step"),
    ({"fine_step": math.nan}, INVALID, "fine_step"),
    ({}, NOT_IN_CONTACT, "right_hand"),   # valid values, but the motion manager is not in multi_contact
])
def test_bad_request_is_refused_with_the_reason(graph, fields, code, reason):
    probe, estimator, _, _ = graph
    res = probe.call(EstimateFriction, topics.ESTIMATE, request(**fields))
    assert not res.success
    assert res.code == code, res.message
    assert reason in res.message
    assert estimator.alive()


def test_refusals_leave_no_result_and_no_setpoint(graph):
    probe, _, _, _ = graph
    results = []
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    probe.node.create_subscription(FrictionEstimate, topics.ESTIMATE_RESULT, results.append, latched)
    probe.spin_until(lambda: bool(results), 2.0)
    assert results == []
    assert probe.node.count_publishers(topics.ESTIMATOR_HAND_WRENCH) == 1


def test_estimator_never_subscribes_to_ground_truth(graph):
    probe, _, _, _ = graph
    assert probe.spin_until(lambda: bool(probe.node.get_subscriber_names_and_types_by_node(
        topics.FRICTION_ESTIMATOR, "/")), 20)
    subscribed = [name for name, _ in probe.node.get_subscriber_names_and_types_by_node(topics.FRICTION_ESTIMATOR, "/")]
    assert topics.absolute(topics.LEFT_ANKLE_FT) in subscribed and topics.absolute(topics.IMU) in subscribed
    assert not [t for t in subscribed if t.startswith(topics.absolute(topics.GROUND_TRUTH))]


def test_a_run_scheduled_out_of_contact_ends_at_its_start_tick_untouched(graph):
    """(Last in the module: it publishes an aborted result.) A request for a later start tick is accepted at once and checks the contact when that
    tick comes: out of multi_contact it aborts there, saying so, and changes nothing."""
    probe, estimator, joints, _ = graph
    now = messages.stamp_seconds(joints[-1])
    res = probe.call(EstimateFriction, topics.ESTIMATE, request(start_time=now + 1.0), timeout=60.0)
    assert not res.success
    assert res.code == NOT_IN_CONTACT and "at the start tick" in res.message, res.message
    assert "friction was not touched" in res.message
    assert estimator.alive()

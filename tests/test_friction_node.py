"""The friction_estimator node over DDS: bad requests are refused with the reason and change nothing;
it reads sensor topics only."""
from __future__ import annotations

import math

import pytest
from escher_interfaces.msg import FrictionEstimate
from escher_interfaces.srv import EstimateFriction
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from rosgraph import NodeProcess, Probe

pytestmark = pytest.mark.dds
DOMAIN = 62


@pytest.fixture(scope="module")
def graph():
    with NodeProcess("escher_comms.comms_manager", DOMAIN, {"scenario": "box"}) as comms, \
            NodeProcess("escher_motion.motion_manager", DOMAIN) as motion, \
            NodeProcess("escher_friction.friction_estimator", DOMAIN) as estimator:
        with Probe(DOMAIN) as probe:
            joints = []
            probe.node.create_subscription(JointState, "/joint_states", joints.append, 10)
            assert probe.spin_until(lambda: len(joints) > 10, 60), comms.output()
            client = probe.node.create_client(EstimateFriction, "/friction_estimator/estimate")
            assert client.wait_for_service(timeout_sec=60), estimator.output()
            yield probe, estimator, joints, motion


def request(**fields):
    base = dict(hand="right", normal_force=15.0, step=0.5, step_period=1.0, hold_time=3.5,
                max_tangential_force=30.0, direction="y")
    base.update(fields)
    return EstimateFriction.Request(**base)


@pytest.mark.parametrize("fields,reason", [
    ({"normal_force": 0.0}, "normal_force"),
    ({"normal_force": -5.0}, "normal_force"),
    ({"normal_force": math.nan}, "normal_force"),
    ({"step": 0.0}, "step"),
    ({"step": -0.5}, "step"),
    ({"step": math.inf}, "step"),
    ({"hand": "third"}, "unknown hand"),
    ({"direction": "up"}, "direction"),
    ({"hold_time": math.nan}, "hold_time"),
    ({"start_time": math.nan}, "start_time"),
    ({"start_time": -1.0}, "start_time"),
    ({"start_time": 1e-3}, "in the past"),   # the sim is seconds in: that tick is gone
    ({"fine_step": 0.5}, "fine_step"),        # must be smaller than step (0.5)
    ({"fine_step": -0.1}, "fine_step"),
    ({"fine_step": math.nan}, "fine_step"),
    ({}, "not in contact"),     # valid values, but the motion manager is not in multi_contact
])
def test_bad_request_is_refused_with_the_reason(graph, fields, reason):
    probe, estimator, _, _ = graph
    res = probe.call(EstimateFriction, "/friction_estimator/estimate", request(**fields))
    assert not res.success
    assert reason in res.message
    assert estimator.alive()


def test_refusals_leave_no_result_and_no_setpoint(graph):
    probe, _, _, _ = graph
    results = []
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    probe.node.create_subscription(FrictionEstimate, "/friction_estimator/result", results.append, latched)
    probe.spin_until(lambda: bool(results), 2.0)
    assert results == []
    assert probe.node.count_publishers("/friction_estimator/hand_wrench") == 1


def test_estimator_never_subscribes_to_ground_truth(graph):
    probe, _, _, _ = graph
    assert probe.spin_until(lambda: bool(probe.node.get_subscriber_names_and_types_by_node(
        "friction_estimator", "/")), 20)
    topics = [name for name, _ in probe.node.get_subscriber_names_and_types_by_node("friction_estimator", "/")]
    assert "/left_ankle_ft/wrench" in topics and "/pelvis_imu/imu" in topics
    assert not [t for t in topics if t.startswith("/ground_truth")]


def test_a_run_scheduled_out_of_contact_ends_at_its_start_tick_untouched(graph):
    """(Last in the module: it publishes an aborted result.) A request for a later start tick is accepted at once and checks the contact when that
    tick comes: out of multi_contact it aborts there, saying so, and changes nothing."""
    probe, estimator, joints, _ = graph
    now = joints[-1].header.stamp.sec + joints[-1].header.stamp.nanosec * 1e-9
    res = probe.call(EstimateFriction, "/friction_estimator/estimate", request(start_time=now + 1.0), timeout=60.0)
    assert not res.success
    assert "at the start tick" in res.message and "not in contact" in res.message, res.message
    assert "friction was not touched" in res.message
    assert estimator.alive()

"""The motion_manager node over real DDS: a separate process, services and latched topics.

The test process plays the sensor side (/clock, joint_states, pelvis/odom of a robot standing
still, or moving its right elbow) so that the node's own Pinocchio kinematics feed the core.
Refusals and state changes are checked by their codes (MotionState's constants).
"""
from __future__ import annotations

import math
import os
import subprocess
import sys
import time

import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from escher_core import messages, topics
from escher_core.model import RobotModel, names
from escher_interfaces.msg import MotionState as M
from escher_ros.conversions import fill_vector, time_from_seconds
from tests.graph.support import domain, ros_env

pytestmark = pytest.mark.dds

DOMAIN = domain("motion_manager")
LATCHED = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=2,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10)


class Harness:
    def __init__(self):
        from escher_interfaces.msg import ContactSet, HandWrenchSetpoint, MotionState
        from escher_interfaces.srv import SetBehavior, SetContact
        from nav_msgs.msg import Odometry
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Bool
        from std_srvs.srv import SetBool
        self.types = dict(SetBehavior=SetBehavior, SetContact=SetContact, SetBool=SetBool,
                          JointState=JointState, Odometry=Odometry, Clock=Clock, MotionState=MotionState)
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=DOMAIN)
        self.node = rclpy.create_node("motion_manager_test", context=self.ctx)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        n = self.node
        self.set_behavior = n.create_client(SetBehavior, topics.SET_BEHAVIOR)
        self.set_contact = n.create_client(SetContact, topics.SET_CONTACT)
        self.suspend = n.create_client(SetBool, topics.SUSPEND_SLIP_SAFEGUARD)
        self.states, self.wrenches, self.contact_sets, self.active = [], [], [], []
        n.create_subscription(MotionState, topics.MOTION_STATE, self.states.append, LATCHED)
        n.create_subscription(HandWrenchSetpoint, topics.MOTION_HAND_WRENCH, self.wrenches.append, LATCHED)
        n.create_subscription(ContactSet, topics.CONTACT_SET, self.contact_sets.append, LATCHED)
        n.create_subscription(Bool, topics.CONTROLLER_ACTIVE, self.active.append, LATCHED)
        self.pub_js = n.create_publisher(JointState, topics.JOINT_STATES, RELIABLE)
        self.pub_odom = n.create_publisher(Odometry, topics.ODOMETRY, RELIABLE)
        self.pub_clock = n.create_publisher(Clock, topics.CLOCK, RELIABLE)
        self.model = RobotModel()
        q = self.model.neutral_q()
        self.model.update(q, np.zeros(self.model.nv))
        q[2] = -min(self.model.contact_points_world("left_foot")[:, 2])    # soles on z = 0
        self.q = q
        self.t = 0.0

    def spin(self, seconds: float):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.ex.spin_once(timeout_sec=0.01)

    def call(self, client, request, timeout=10.0):
        fut = client.call_async(request)
        end = time.monotonic() + timeout
        while not fut.done() and time.monotonic() < end:
            self.ex.spin_once(timeout_sec=0.01)
        assert fut.done(), f"no answer from {client.srv_name} within {timeout} s"
        return fut.result()

    def behavior(self, name):
        return self.call(self.set_behavior, self.types["SetBehavior"].Request(behavior=name))

    def contact(self, hand, in_contact, force=0.0):
        return self.call(self.set_contact, self.types["SetContact"].Request(
            hand=hand, in_contact=in_contact, normal_force=force))

    def stream(self, sim_seconds: float, dt=0.005, elbow_rate=0.0, tilt=0.0, until=None):
        """Publish a standing robot's sensors for sim_seconds of sim time (stamps advance by dt)."""
        joint_names = self.model.joint_names
        vel = np.zeros(len(joint_names))
        vel[joint_names.index("r_elbow_pitch")] = elbow_rate
        for _ in range(int(round(sim_seconds / dt))):
            self.t = round(self.t + dt, 9)
            stamp = time_from_seconds(self.t)
            self.pub_clock.publish(self.types["Clock"](clock=stamp))
            od = self.types["Odometry"]()
            od.header.stamp, od.header.frame_id, od.child_frame_id = stamp, names.WORLD_FRAME, names.BASE_FRAME
            fill_vector(od.pose.pose.position, self.q[:3])
            od.pose.pose.orientation.y = math.sin(tilt / 2)
            od.pose.pose.orientation.w = math.cos(tilt / 2)
            self.pub_odom.publish(od)
            js = self.types["JointState"]()
            js.header.stamp = stamp
            js.name = list(joint_names)
            js.position = [float(v) for v in self.q[7:]]
            js.velocity = [float(v) for v in vel]
            js.effort = [0.0] * len(joint_names)
            self.pub_js.publish(js)
            self.ex.spin_once(timeout_sec=0.002)
            if until is not None and until():
                break
        self.spin(0.2)

    def close(self):
        self.node.destroy_node()
        rclpy.shutdown(context=self.ctx)


@pytest.fixture(scope="module")
def graph():
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    proc = subprocess.Popen(   # the defaults of config/motion_manager.yaml, with a shorter stand
        [sys.executable, "-m", "escher_motion.motion_manager", "--ros-args", "-p", "min_stand_time:=0.2"],
        env=ros_env(DOMAIN), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    h = Harness()
    try:
        for client in (h.set_behavior, h.set_contact, h.suspend):
            assert client.wait_for_service(timeout_sec=30.0), f"{client.srv_name} not offered"
        h.spin(0.5)
        yield h
    finally:
        h.close()
        proc.terminate()
        try:
            out, _ = proc.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, _ = proc.communicate()
        print(out)


def last(msgs):
    assert msgs, "nothing received"
    return msgs[-1]


def test_initial_state_is_latched(graph):
    from rcl_interfaces.srv import GetParameters
    client = graph.node.create_client(GetParameters, topics.get_parameters(topics.MOTION_MANAGER))
    assert client.wait_for_service(timeout_sec=10.0)
    r = graph.call(client, GetParameters.Request(names=["use_sim_time", "slip_velocity_threshold",
                                                        "min_stand_time"]))
    assert r.values[0].bool_value is True
    assert r.values[1].double_value == pytest.approx(0.1)
    assert r.values[2].double_value == pytest.approx(0.2)
    s = last(graph.states)
    assert (s.behavior, s.locomotion, s.manipulation, s.attention) == ("stand_prep", "prep", "slave", "slave")
    assert last(graph.active).data is False
    assert list(last(graph.contact_sets).names) == []


def test_malformed_illegal_and_unsupported_requests_change_nothing(graph):
    n_states = len(graph.states)
    for name, code, expect in [("jump", M.INVALID_REQUEST, "'jump'"), ("", M.INVALID_REQUEST, "stand_prep"),
                               ("stand_manipulate", M.ILLEGAL_TRANSITION, "stand_prep -> stand_manipulate"),
                               ("multi_contact", M.ILLEGAL_TRANSITION, "multi_contact"),
                               ("walk", M.ILLEGAL_TRANSITION, "stand_prep -> walk"),   # walking is built (issue 13)
                               ("get_up", M.NOT_SUPPORTED, "get_up"),
                               ("fall", M.DETECTION_ONLY, "fall"), ("stand", M.NO_STATE_ESTIMATE, "stand")]:
        r = graph.behavior(name)
        assert not r.success and r.code == code and expect in r.message, (name, r.message)
        assert r.behavior == "stand_prep"
    for hand, force, code, expect in [("middle", 15.0, M.INVALID_REQUEST, "accepted: left_hand, right_hand"),
                                      ("right", 15.0, M.INVALID_REQUEST, "accepted: left_hand, right_hand"),
                                      ("right_hand", float("nan"), M.INVALID_REQUEST, "normal_force"),
                                      ("right_hand", -1.0, M.INVALID_REQUEST, "normal_force"),
                                      ("right_hand", 15.0, M.WRONG_BEHAVIOR, "stand_prep")]:
        r = graph.contact(hand, True, force)
        assert not r.success and r.code == code and expect in r.message, (hand, force, r.message)
    r = graph.call(graph.suspend, graph.types["SetBool"].Request(data=True))
    assert not r.success and "multi_contact" in r.message      # std_srvs/SetBool has no code
    graph.spin(0.3)
    assert len(graph.states) == n_states and last(graph.states).behavior == "stand_prep"


def test_legal_changes_reach_the_latched_state(graph):
    r = graph.behavior("idle")
    assert r.success and r.behavior == "idle"
    graph.spin(0.3)
    assert last(graph.states).behavior == "idle" and last(graph.states).locomotion == "idle"
    r = graph.behavior("stand_prep")
    assert r.success
    graph.spin(0.3)
    assert last(graph.states).behavior == "stand_prep"


def test_stand_manipulate_multi_contact_and_back(graph):
    graph.stream(0.2)
    r = graph.behavior("stand")
    assert r.success, r.message
    graph.spin(0.3)
    assert last(graph.active).data is True
    assert dict(zip(last(graph.contact_sets).names, last(graph.contact_sets).weights)) == \
        {"left_foot": 1.0, "right_foot": 1.0}
    r = graph.behavior("stand_manipulate")
    assert not r.success and r.code == M.NOT_STABLE, r.message  # not yet a stable stand of 0.2 s
    graph.stream(0.3)
    assert graph.behavior("stand_manipulate").success
    assert graph.behavior("multi_contact").code == M.NEEDS_CONTACT   # needs a signalled hand contact
    t0 = graph.t
    r = graph.contact("right_hand", True, 15.0)
    assert r.success, r.message
    graph.stream(2.0)
    s = last(graph.states)
    assert (s.behavior, s.locomotion, s.manipulation) == ("multi_contact", "multi_contact", "multi_contact")
    assert list(s.contacts) == ["right_hand"] and s.contact_weights[0] == pytest.approx(1.0)
    right = [w for w in graph.wrenches if w.hand == "right_hand"]
    assert right[-1].wrench.force.z == pytest.approx(15.0) and right[-1].weight == pytest.approx(1.0)
    assert right[-1].header.frame_id == names.CONTACT_FRAMES["right_hand"]
    first_full = next(w for w in right if w.wrench.force.z >= 15.0 - 1e-9)
    t_full = messages.stamp_seconds(first_full)
    assert t_full - t0 >= 1.0                                    # loaded to 15 N over >= 1 s
    cs = last(graph.contact_sets)
    assert dict(zip(cs.names, cs.weights))["right_hand"] == pytest.approx(1.0)
    r = graph.behavior("stand")
    assert not r.success and r.code == M.ILLEGAL_TRANSITION
    r = graph.behavior("stand_manipulate")
    assert r.success and r.behavior == "multi_contact"           # deloading first
    graph.stream(2.0, until=lambda: graph.states and graph.states[-1].behavior == "stand_manipulate")
    assert last(graph.states).behavior == "stand_manipulate"
    assert last(graph.wrenches).wrench.force.z == 0.0
    assert "right_hand" not in last(graph.contact_sets).names


def test_hand_moving_in_contact_trips_the_safeguard(graph):
    assert last(graph.states).behavior == "stand_manipulate"
    assert graph.contact("right_hand", True, 15.0).success
    graph.stream(0.3)
    assert last(graph.states).behavior == "multi_contact"
    graph.stream(0.5, elbow_rate=1.0,
                 until=lambda: graph.states[-1].behavior != "multi_contact")
    s = last(graph.states)
    assert s.behavior == "stand_manipulate" and list(s.contacts) == []
    assert s.code == M.SLIP_DETECTED and "right_hand" in s.message
    assert last(graph.active).data is True


def test_late_joiner_gets_the_state_and_tilt_is_a_fall(graph):
    from escher_interfaces.msg import MotionState
    got = []
    sub = graph.node.create_subscription(MotionState, topics.MOTION_STATE, got.append, LATCHED)
    graph.spin(1.0)
    assert got and got[-1].behavior == "stand_manipulate"
    graph.node.destroy_subscription(sub)
    graph.stream(0.3, tilt=0.8)
    s = last(graph.states)
    assert s.behavior == "fall" and s.code == M.FALL_DETECTED and "tilt" in s.message
    assert last(graph.active).data is False and list(last(graph.contact_sets).names) == []

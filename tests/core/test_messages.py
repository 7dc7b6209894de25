"""Reading ROS messages into numbers (escher_core.messages), written once for every node and the
offline tools: stamps (also of a serialized message), JointState + Odometry -> (q, v)."""
from __future__ import annotations

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.serialization import serialize_message
from sensor_msgs.msg import Imu, JointState

from escher_core import messages


@pytest.mark.parametrize("msg", [JointState(), Odometry(), WrenchStamped(), Imu()])
def test_the_stamp_of_a_serialized_message_is_read_without_deserializing(msg):
    msg.header.stamp = Time(sec=1234, nanosec=567_000_001)
    assert messages.cdr_header_stamp_nanoseconds(serialize_message(msg)) == 1234_567_000_001
    assert messages.stamp_nanoseconds(msg) == 1234_567_000_001
    assert messages.stamp_seconds(msg) == pytest.approx(1234.567000001, abs=1e-9)


def test_a_truncated_message_has_no_stamp():
    with pytest.raises(ValueError, match="too short"):
        messages.cdr_header_stamp_nanoseconds(b"\x00\x01\x00\x00\x01")


def odometry() -> Odometry:
    o = Odometry()
    o.pose.pose.position.x, o.pose.pose.position.z = 0.1, 0.98
    o.pose.pose.orientation.z, o.pose.pose.orientation.w = 0.6, 0.8
    o.twist.twist.linear.y, o.twist.twist.angular.z = -0.2, 0.3
    return o


def test_robot_state_is_pinocchios_free_flyer_in_the_models_joint_order():
    order = messages.JointOrder(["a", "b", "c"])
    js = JointState(name=["c", "a", "b"], position=[3.0, 1.0, 2.0], velocity=[30.0, 10.0, 20.0])
    q, v, effort = messages.robot_state(odometry(), js, order)
    assert q.tolist() == [0.1, 0.0, 0.98, 0.0, 0.0, 0.6, 0.8, 1.0, 2.0, 3.0]
    assert v.tolist() == [0.0, -0.2, 0.0, 0.0, 0.0, 0.3, 10.0, 20.0, 30.0]
    assert effort.tolist() == [0.0, 0.0, 0.0]          # no effort in the message: zeros
    js.name = ["b", "c", "a"]                         # a new name list: a new index
    js.effort = [-2.0, -3.0, -1.0]
    q, _, effort = messages.robot_state(odometry(), js, order)
    assert q[7:].tolist() == [2.0, 3.0, 1.0] and effort.tolist() == [-1.0, -2.0, -3.0]


@pytest.mark.parametrize("names,position,velocity,why", [
    (["a", "b"], [1.0, 2.0], [0.0, 0.0], "lacks joints ['c']"),
    (["a", "b", "c"], [1.0, 2.0], [0.0, 0.0, 0.0], "position and velocity for every name"),
    (["a", "b", "c"], [1.0, 2.0, 3.0], [], "position and velocity for every name"),
])
def test_an_incomplete_joint_state_is_refused_saying_what_it_lacks(names, position, velocity, why):
    with pytest.raises(ValueError, match=why.replace("[", r"\[").replace("]", r"\]")):
        messages.robot_state(odometry(), JointState(name=names, position=position, velocity=velocity),
                             messages.JointOrder(["a", "b", "c"]))


def test_time_of_a_builtin_time():
    t = Time(sec=3, nanosec=250_000_000)
    assert messages.time_seconds(t) == 3.25 and messages.time_nanoseconds(t) == 3_250_000_000
    assert np.isclose(messages.time_seconds(Time(sec=0, nanosec=1)), 1e-9)

"""Sensor tick assembly (escher_core.friction.ticks) and the stamp of a serialized message, as the
live friction_estimator uses them while idle (serialized takes) and when a request arrives."""
from __future__ import annotations

import pytest
from builtin_interfaces.msg import Time
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.serialization import serialize_message
from sensor_msgs.msg import Imu, JointState

from escher_core import messages
from escher_core.friction.ticks import SENSOR_TOPICS, TickAssembler
from escher_core.model.robot_model import RobotModel

NAMES = RobotModel().joint_names


def tick_messages(stamp_ns: int) -> dict[str, object]:
    t = Time(sec=stamp_ns // 1_000_000_000, nanosec=stamp_ns % 1_000_000_000)
    odom = Odometry()
    odom.pose.pose.orientation.w = 1.0
    imu = Imu()
    imu.orientation.w = 1.0
    js = JointState(name=NAMES, position=[0.0] * len(NAMES), velocity=[0.0] * len(NAMES))
    out = {"/joint_states": js, "/pelvis/odom": odom, "/left_ankle_ft/wrench": WrenchStamped(),
           "/right_ankle_ft/wrench": WrenchStamped(), "/pelvis_imu/imu": imu}
    for msg in out.values():
        msg.header.stamp = t
    return out


@pytest.mark.parametrize("msg", [JointState(), Odometry(), WrenchStamped(), Imu()])
def test_the_stamp_of_a_serialized_message_is_read_without_deserializing(msg):
    msg.header.stamp = Time(sec=1234, nanosec=567_000_001)
    assert messages.cdr_header_stamp_nanoseconds(serialize_message(msg)) == 1234_567_000_001


def test_a_truncated_message_has_no_stamp():
    with pytest.raises(ValueError, match="too short"):
        messages.cdr_header_stamp_nanoseconds(b"\x00\x01\x00\x00\x01")


def test_ticks_complete_in_stamp_order_and_an_incomplete_one_is_dropped_after_the_horizon():
    a = TickAssembler(NAMES, horizon_ns=5_000_000)
    first = tick_messages(1_000_000)
    del first["/pelvis_imu/imu"]                    # tick 1 ms never completes
    for topic, msg in first.items():
        assert a.add(topic, msg) == []
    done = []
    for k in range(2, 9):                            # ticks 2..8 ms
        for topic, msg in tick_messages(k * 1_000_000).items():
            done += a.add(topic, msg)
    # tick 1 ms is given up once a tick more than 5 ms newer came (at 7 ms); 2..7 then complete
    assert [t.stamp_ns for t in done] == [k * 1_000_000 for k in range(2, 9)]
    assert a.dropped == 1


def test_skip_through_starts_at_the_first_tick_entirely_after_it():
    a = TickAssembler(NAMES)
    half = tick_messages(3_000_000)
    a.add("/joint_states", half["/joint_states"])    # tick 3 ms: its other messages went elsewhere
    a.skip_through(3_000_000)
    for topic in ("/pelvis/odom", "/left_ankle_ft/wrench"):
        assert a.add(topic, half[topic]) == []       # ignored: at or before the skipped stamp
    done = []
    for topic, msg in tick_messages(4_000_000).items():
        done += a.add(topic, msg)
    assert [t.stamp_ns for t in done] == [4_000_000] and a.dropped == 0
    assert set(SENSOR_TOPICS) == set(tick_messages(0))

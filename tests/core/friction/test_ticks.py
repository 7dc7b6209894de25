"""Sensor tick assembly (escher_core.friction.ticks), as the live friction_estimator and the offline
re-estimation use it: ticks complete in stamp order, an incomplete one is given up after the horizon."""
from __future__ import annotations

from builtin_interfaces.msg import Time
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState

from escher_core import topics
from escher_core.friction.ticks import TickAssembler
from escher_core.model import names
from escher_core.model.robot_model import RobotModel

NAMES = RobotModel().joint_names
JOINTS, ODOM, IMU = (topics.absolute(t) for t in (topics.JOINT_STATES, topics.ODOMETRY, topics.IMU))
LEFT_FT = topics.absolute(topics.LEFT_ANKLE_FT)


def tick_messages(stamp_ns: int, namespace: str = "") -> dict[str, object]:
    """One tick's five sensor messages by resolved topic name; the left ankle reads 300 N up."""
    t = Time(sec=stamp_ns // 1_000_000_000, nanosec=stamp_ns % 1_000_000_000)
    odom = Odometry()
    odom.pose.pose.orientation.w = 1.0
    imu = Imu()
    imu.orientation.w = 1.0
    js = JointState(name=NAMES, position=[0.0] * len(NAMES), velocity=[0.0] * len(NAMES))
    left = WrenchStamped()
    left.wrench.force.z = 300.0
    out = {topics.JOINT_STATES: js, topics.ODOMETRY: odom, topics.LEFT_ANKLE_FT: left,
           topics.RIGHT_ANKLE_FT: WrenchStamped(), topics.IMU: imu}
    for msg in out.values():
        msg.header.stamp = t
    return {topics.absolute(name, namespace): msg for name, msg in out.items()}


def test_ticks_complete_in_stamp_order_and_an_incomplete_one_is_dropped_after_the_horizon():
    a = TickAssembler(NAMES, horizon_ns=5_000_000)
    first = tick_messages(1_000_000)
    del first[IMU]                                  # tick 1 ms never completes
    for topic, msg in first.items():
        assert a.add(topic, msg) == []
    done = []
    for k in range(2, 9):                            # ticks 2..8 ms
        for topic, msg in tick_messages(k * 1_000_000).items():
            done += a.add(topic, msg)
    # tick 1 ms is given up once a tick more than 5 ms newer came (at 7 ms); 2..7 then complete
    assert [t.stamp_ns for t in done] == [k * 1_000_000 for k in range(2, 9)]
    assert a.dropped == 1


def test_a_tick_names_its_ankle_wrenches_by_foot_contact():
    a = TickAssembler(NAMES)
    done = []
    for topic, msg in tick_messages(4_000_000).items():
        done += a.add(topic, msg)
    [tick] = done
    assert set(tick.ft) == set(names.FEET)
    assert tick.ft["left_foot"][0].tolist() == [0.0, 0.0, 300.0] and not tick.ft["right_foot"][0].any()


def test_skip_through_starts_at_the_first_tick_entirely_after_it():
    a = TickAssembler(NAMES)
    half = tick_messages(3_000_000)
    a.add(JOINTS, half[JOINTS])                      # tick 3 ms: its other messages went elsewhere
    a.skip_through(3_000_000)
    for topic in (ODOM, LEFT_FT):
        assert a.add(topic, half[topic]) == []       # ignored: at or before the skipped stamp
    done = []
    for topic, msg in tick_messages(4_000_000).items():
        done += a.add(topic, msg)
    assert [t.stamp_ns for t in done] == [4_000_000] and a.dropped == 0
    assert set(a.topics) == set(tick_messages(0))


def test_under_a_namespace_the_ticks_are_made_of_its_topics():
    a = TickAssembler(NAMES, namespace="/r1")
    assert set(a.topics) == set(tick_messages(0, "/r1"))
    for topic, msg in tick_messages(5_000_000).items():   # the root namespace's: not this robot's
        assert a.add(topic, msg) == []
    done = []
    for topic, msg in tick_messages(5_000_000, "/r1").items():
        done += a.add(topic, msg)
    assert [t.stamp_ns for t in done] == [5_000_000]

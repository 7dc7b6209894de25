"""rclpy helpers shared by bag_recorder and bag_player: message classes from type names,
QoS conversion between rclpy.qos.QoSProfile and the bag's rosbags Qos, stop-on-signal."""
from __future__ import annotations

import importlib
import signal
import threading

from rclpy.duration import Duration
from rclpy.qos import (DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile,
                       ReliabilityPolicy)
from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness, QosReliability,
                                QosTime)


def message_class(msgtype: str):
    """'pkg/msg/Type' (or 'pkg/Type') -> the generated Python class, e.g. sensor_msgs.msg.JointState.
    Raises ValueError naming the type when it has no Python typesupport in this environment."""
    parts = msgtype.split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3 or parts[1] != "msg":
        raise ValueError(f"message type {msgtype!r} is not of the form 'pkg/msg/Type'")
    try:
        return getattr(importlib.import_module(f"{parts[0]}.msg"), parts[2])
    except (ImportError, AttributeError) as err:
        raise ValueError(f"message type {msgtype} is not importable here ({err})") from None


def _time(d: Duration) -> QosTime:
    sec, nsec = divmod(int(d.nanoseconds), 1_000_000_000)
    return QosTime(sec, nsec)


def to_bag_qos(profile: QoSProfile) -> Qos:
    """rclpy QoSProfile (e.g. a publisher's offered QoS) -> rosbags Qos for the bag."""
    return Qos(
        history=QosHistory[profile.history.name],
        depth=int(profile.depth),
        reliability=QosReliability[profile.reliability.name],
        durability=QosDurability[profile.durability.name],
        deadline=_time(profile.deadline),
        lifespan=_time(profile.lifespan),
        liveliness=QosLiveliness[profile.liveliness.name],
        liveliness_lease_duration=_time(profile.liveliness_lease_duration),
        avoid_ros_namespace_conventions=bool(profile.avoid_ros_namespace_conventions),
    )


def to_rclpy_qos(qos: Qos) -> QoSProfile:
    """rosbags Qos -> rclpy QoSProfile (history, depth, reliability, durability)."""
    return QoSProfile(
        history=HistoryPolicy[qos.history.name],
        depth=max(1, int(qos.depth)),
        reliability=ReliabilityPolicy[qos.reliability.name],
        durability=DurabilityPolicy[qos.durability.name],
        liveliness=LivelinessPolicy.AUTOMATIC,
    )


def stop_on_signals() -> threading.Event:
    """An event set by SIGINT or SIGTERM (rclpy must be initialised without its own handlers)."""
    stop = threading.Event()

    def handler(signum, _frame):
        stop.set()

    signal.signal(signal.SIGINT, handler)
    signal.signal(signal.SIGTERM, handler)
    return stop

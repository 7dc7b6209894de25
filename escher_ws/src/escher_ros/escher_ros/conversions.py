"""Filling ROS messages from numbers: the writing side of escher_core.messages, written once.

Times: sim time in s or ns -> builtin_interfaces/Time. Vectors, quaternions (x y z w) and wrenches
(force N, torque N*m) into the fields of a message the caller owns (a node builds its messages
once and refills them each tick).
"""
from __future__ import annotations

import array

import numpy as np
from builtin_interfaces.msg import Time


def time_from_ns(ns: int) -> Time:
    """A builtin_interfaces/Time of `ns` nanoseconds."""
    sec, nanosec = divmod(int(ns), 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def time_from_seconds(t: float) -> Time:
    """Sim time t (s) as builtin_interfaces/Time, rounded to the nanosecond."""
    return time_from_ns(int(round(t * 1e9)))


def stamped(msg, stamp_ns: int):
    """`msg` with header.stamp set to `stamp_ns` (ns); returns msg."""
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(stamp_ns), 1_000_000_000)
    return msg


def fill_vector(target, values) -> None:
    """target.x, .y, .z (Vector3, Point) from three numbers."""
    target.x, target.y, target.z = (float(values[0]), float(values[1]), float(values[2]))


def fill_quaternion(target, xyzw) -> None:
    """target.x, .y, .z, .w from a quaternion x y z w."""
    target.x, target.y, target.z, target.w = (float(v) for v in xyzw)


def fill_wrench(target, force, torque=(0.0, 0.0, 0.0)) -> None:
    """A geometry_msgs/Wrench from force (N) and torque (N*m)."""
    fill_vector(target.force, force)
    fill_vector(target.torque, torque)


def float_array(values: np.ndarray) -> array.array:
    """values as array.array('d'): a message's float64 sequence takes it without a per-element check."""
    out = array.array("d")
    out.frombytes(np.ascontiguousarray(values, dtype=float).tobytes())
    return out

"""Read ROS messages into numpy arrays, duck-typed.

The functions read attributes only (`msg.header.stamp.sec`, `msg.position`, ...), so they take
rclpy messages live and the messages that `rosbags` deserialises from a bag alike: the same
code turns a live stream and a recorded one into the same numbers (offline replay == live).
No rclpy import here.
"""
from __future__ import annotations

import struct

import numpy as np


def time_seconds(t) -> float:
    """A builtin_interfaces/Time (sec, nanosec) in s."""
    return t.sec + t.nanosec * 1e-9


def time_nanoseconds(t) -> int:
    """A builtin_interfaces/Time (sec, nanosec) in ns."""
    return int(t.sec) * 1_000_000_000 + int(t.nanosec)


def stamp_seconds(msg) -> float:
    """header.stamp of a stamped message, in s."""
    return time_seconds(msg.header.stamp)


def stamp_nanoseconds(msg) -> int:
    """header.stamp of a stamped message, in ns."""
    return time_nanoseconds(msg.header.stamp)


def cdr_header_stamp_nanoseconds(data: bytes) -> int:
    """header.stamp (ns) of a CDR-serialized message whose first field is a std_msgs/Header
    (JointState, Odometry, WrenchStamped, Imu, ...), read without deserializing the message:
    after the 4-byte encapsulation header come stamp.sec (int32) and stamp.nanosec (uint32), in
    the byte order the encapsulation names (0x0001 little endian, 0x0000 big endian)."""
    if len(data) < 12:
        raise ValueError(f"{len(data)} bytes: too short for a CDR message with a header")
    order = "<" if data[1] & 1 else ">"
    sec, nanosec = struct.unpack_from(order + "iI", data, 4)
    return sec * 1_000_000_000 + nanosec


def vector3(v) -> np.ndarray:
    return np.array([v.x, v.y, v.z], dtype=float)


def quaternion_xyzw(q) -> np.ndarray:
    return np.array([q.x, q.y, q.z, q.w], dtype=float)


def wrench(msg) -> tuple[np.ndarray, np.ndarray]:
    """(force N, torque N*m) of a WrenchStamped, in its header frame."""
    return vector3(msg.wrench.force), vector3(msg.wrench.torque)


def imu(msg) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(specific force m/s^2, angular rate rad/s, orientation xyzw) of a sensor_msgs/Imu."""
    return vector3(msg.linear_acceleration), vector3(msg.angular_velocity), quaternion_xyzw(msg.orientation)


class JointOrder:
    """Reads JointState arrays in a fixed joint order (the robot model's), by name.

    The index from a message's name list to `joint_names` is computed once and reused while the
    messages keep the same list (a sensor stream always does).
    """

    def __init__(self, joint_names) -> None:
        self.joint_names = list(joint_names)
        self._names: tuple[str, ...] | None = None
        self._index: np.ndarray | None = None

    def index(self, names) -> np.ndarray:
        """Positions in `names` of the joints; ValueError naming the missing ones."""
        key = tuple(names)
        if key != self._names:
            where = {name: i for i, name in enumerate(key)}
            missing = [n for n in self.joint_names if n not in where]
            if missing:
                raise ValueError(f"joint state lacks joints {missing[:5]}{'...' if len(missing) > 5 else ''}")
            self._index = np.fromiter((where[n] for n in self.joint_names), dtype=int, count=len(self.joint_names))
            self._names = key
        return self._index

    def arrays(self, msg) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(position rad, velocity rad/s, effort N*m) of a JointState in joint order. Position and
        velocity are required for every name (ValueError otherwise); a missing effort reads 0."""
        order = self.index(msg.name)
        n = len(msg.name)
        if len(msg.position) != n or len(msg.velocity) != n:
            raise ValueError("joint state needs position and velocity for every name")
        effort = np.asarray(msg.effort, dtype=float)
        return (np.asarray(msg.position, dtype=float)[order], np.asarray(msg.velocity, dtype=float)[order],
                effort[order] if effort.size == n else np.zeros(len(order)))


def odometry_base(msg) -> tuple[np.ndarray, np.ndarray]:
    """Floating base of a nav_msgs/Odometry (REP 105: pose in the world, twist in the child frame).

    Returns (q_base[7] = position m + quaternion xyzw, v_base[6] = linear m/s + angular rad/s in
    the base frame): Pinocchio's free-flyer convention.
    """
    p = msg.pose.pose
    q_base = np.concatenate([vector3(p.position), quaternion_xyzw(p.orientation)])
    t = msg.twist.twist
    v_base = np.concatenate([vector3(t.linear), vector3(t.angular)])
    return q_base, v_base


def robot_state(odom_msg, joint_msg, order: JointOrder) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, v, effort) in Pinocchio's free-flyer convention (docs/architecture.md) from an
    odometry and a joint state: q = [base position, quaternion xyzw, joints], v = [base linear,
    angular in the base frame, joint rates]."""
    q_base, v_base = odometry_base(odom_msg)
    pos, vel, eff = order.arrays(joint_msg)
    return np.concatenate([q_base, pos]), np.concatenate([v_base, vel]), eff

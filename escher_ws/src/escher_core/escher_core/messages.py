"""Read ROS messages into numpy arrays, duck-typed.

The functions read attributes only (`msg.header.stamp.sec`, `msg.position`, ...), so they take
rclpy messages live and the messages that `rosbags` deserialises from a bag alike: the same
code turns a live stream and a recorded one into the same numbers (offline replay == live).
No rclpy import here.
"""
from __future__ import annotations

import struct

import numpy as np


def stamp_seconds(msg) -> float:
    """header.stamp of a stamped message, in s."""
    stamp = msg.header.stamp
    return stamp.sec + stamp.nanosec * 1e-9


def stamp_nanoseconds(msg) -> int:
    stamp = msg.header.stamp
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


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


def joint_arrays(msg, joint_names: list[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(position, velocity, effort) of a JointState, reordered to `joint_names`.

    Raises ValueError naming the missing joints when the message lacks some.
    """
    index = {name: i for i, name in enumerate(msg.name)}
    missing = [n for n in joint_names if n not in index]
    if missing:
        raise ValueError(f"joint state lacks joints {missing[:5]}{'...' if len(missing) > 5 else ''}")
    order = np.fromiter((index[n] for n in joint_names), dtype=int, count=len(joint_names))

    def pick(values) -> np.ndarray:
        arr = np.asarray(values, dtype=float)
        return arr[order] if arr.size == len(msg.name) else np.zeros(len(joint_names))

    return pick(msg.position), pick(msg.velocity), pick(msg.effort)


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


def robot_configuration(odom_msg, joint_msg, joint_names: list[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q, v, effort) in Pinocchio's free-flyer convention from an odometry and a joint state."""
    q_base, v_base = odometry_base(odom_msg)
    pos, vel, eff = joint_arrays(joint_msg, joint_names)
    return np.concatenate([q_base, pos]), np.concatenate([v_base, vel]), eff

"""Rotations and the 3-D cross product, written once for the simulator, the estimator, the
controller and the three-link world. Quaternions are (x, y, z, w), as in PyBullet and Pinocchio's
free-flyer q; matrices rotate frame vectors into the world.
"""
from __future__ import annotations

import math

import numpy as np


def cross(a, b) -> np.ndarray:
    """a x b for two 3-vectors (np.cross costs ~25-50 us a call on small vectors; this ~2 us)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def quat_to_matrix(q_xyzw) -> np.ndarray:
    """Rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = q_xyzw
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def tilt_angle(q_xyzw) -> float:
    """Angle (rad) between a frame's z axis and the world z axis: acos of R[2, 2] of the quaternion
    (x, y, z, w), normalized first; ValueError for a zero or non-finite one."""
    x, y, z, w = (float(v) for v in q_xyzw)
    n2 = x * x + y * y + z * z + w * w
    if not math.isfinite(n2) or n2 < 1e-12:
        raise ValueError("orientation quaternion must be finite and non-zero")
    cos_tilt = 1.0 - 2.0 * (x * x + y * y) / n2     # R[2, 2]
    return math.acos(min(1.0, max(-1.0, cos_tilt)))


def matrix_to_quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w) of a rotation matrix, w >= 0.

    While w is the largest component (rotations up to 90 degrees) x, y, z come from the diagonal and
    take their signs from R - R^T (= 4 w [x y z] skew); beyond, those differences vanish near a half
    turn, so the largest of x, y, z comes from the diagonal and the others from R + R^T (Shepperd)."""
    d = (1.0 + R[0, 0] + R[1, 1] + R[2, 2], 1.0 + R[0, 0] - R[1, 1] - R[2, 2],
         1.0 - R[0, 0] + R[1, 1] - R[2, 2], 1.0 - R[0, 0] - R[1, 1] + R[2, 2])
    w, x, y, z = (np.sqrt(max(0.0, v)) / 2.0 for v in d)
    k = int(np.argmax(d))
    if k == 0:
        x = np.copysign(x, R[2, 1] - R[1, 2])
        y = np.copysign(y, R[0, 2] - R[2, 0])
        z = np.copysign(z, R[1, 0] - R[0, 1])
    elif k == 1:
        w, y, z = (R[2, 1] - R[1, 2]) / (4 * x), (R[0, 1] + R[1, 0]) / (4 * x), (R[0, 2] + R[2, 0]) / (4 * x)
    elif k == 2:
        w, x, z = (R[0, 2] - R[2, 0]) / (4 * y), (R[0, 1] + R[1, 0]) / (4 * y), (R[1, 2] + R[2, 1]) / (4 * y)
    else:
        w, x, y = (R[1, 0] - R[0, 1]) / (4 * z), (R[0, 2] + R[2, 0]) / (4 * z), (R[1, 2] + R[2, 1]) / (4 * z)
    q = np.array([x, y, z, w])
    return q / np.linalg.norm(q) * (1.0 if w >= 0.0 else -1.0)


def yaw_of(R) -> float:
    """Heading (rad) of a rotation matrix: the angle of its x axis in the world x-y plane."""
    return float(np.arctan2(R[1][0], R[0][0]))


def rot_z(yaw: float) -> np.ndarray:
    """Rotation matrix of a pure yaw (rad) about the world z axis."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def wrap_angle(a: float) -> float:
    """a (rad) wrapped to [-pi, pi)."""
    return float((a + np.pi) % (2.0 * np.pi) - np.pi)

"""The URDF's joint tree as tf sees it: one transform per joint, parent link -> child link.

What robot_state_publisher computes (and this module does without ROS): each fixed joint is a
constant transform (/tf_static); each revolute joint's is its origin composed with the rotation q
about its axis, T = T_origin * Rot(axis, q) (/tf). Translations in m, quaternions (x, y, z, w),
vectorised over the joints so that a tick costs tens of microseconds.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

MOVING = ("revolute", "continuous")


def _floats(text: str | None, default: str) -> np.ndarray:
    return np.array([float(x) for x in (text or default).split()])


def rpy_to_quat(rpy) -> np.ndarray:
    """Quaternion (x, y, z, w) of URDF roll-pitch-yaw (fixed axes x, y, z: R = Rz Ry Rx)."""
    r, p, y = (0.5 * a for a in rpy)
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                     cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy])


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton products a * b of quaternions (x, y, z, w), row by row ((n, 4) or (4,))."""
    ax, ay, az, aw = np.moveaxis(a, -1, 0)
    bx, by, bz, bw = np.moveaxis(b, -1, 0)
    return np.stack([aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz], axis=-1)


@dataclass(frozen=True)
class Joint:
    name: str
    kind: str            # URDF joint type
    parent: str          # parent link
    child: str           # child link
    xyz: np.ndarray      # (3,) m, origin in the parent link
    quat: np.ndarray     # (4,) origin rotation (x, y, z, w)
    axis: np.ndarray     # (3,) unit axis in the child frame


class KinematicTree:
    """The joints of a URDF: `fixed` (static transforms) and `moving` (by joint position)."""

    def __init__(self, urdf_text: str):
        root = ET.fromstring(urdf_text)
        self.name = root.get("name", "")
        self.links = [link.get("name") for link in root.iter("link")]
        joints = []
        for j in root.iter("joint"):
            origin = j.find("origin")
            axis = _floats(j.find("axis").get("xyz") if j.find("axis") is not None else None, "1 0 0")
            joints.append(Joint(j.get("name"), j.get("type"), j.find("parent").get("link"),
                                j.find("child").get("link"),
                                _floats(origin.get("xyz") if origin is not None else None, "0 0 0"),
                                rpy_to_quat(_floats(origin.get("rpy") if origin is not None else None, "0 0 0")),
                                axis / np.linalg.norm(axis)))
        unsupported = [j.name for j in joints if j.kind not in MOVING + ("fixed",)]
        if unsupported:
            raise ValueError(f"joints of unsupported types (revolute, continuous, fixed only): {unsupported}")
        self.fixed = [j for j in joints if j.kind == "fixed"]
        self.moving = [j for j in joints if j.kind in MOVING]
        self.moving_names = [j.name for j in self.moving]
        children = {j.child for j in joints}
        roots = [link for link in self.links if link not in children]
        if len(roots) != 1:
            raise ValueError(f"a URDF tree has one root link, found {roots}")
        self.root = roots[0]
        self._xyz = np.array([j.xyz for j in self.moving]).reshape(-1, 3)
        self._quat = np.array([j.quat for j in self.moving]).reshape(-1, 4)
        self._axis = np.array([j.axis for j in self.moving]).reshape(-1, 3)

    @classmethod
    def from_file(cls, path: str | Path) -> "KinematicTree":
        return cls(Path(path).read_text())

    def static_transforms(self) -> list[tuple[str, str, np.ndarray, np.ndarray]]:
        """(parent, child, translation, quaternion) of every fixed joint."""
        return [(j.parent, j.child, j.xyz, j.quat) for j in self.fixed]

    def moving_transforms(self, positions) -> tuple[np.ndarray, np.ndarray]:
        """Translations (n, 3) and quaternions (n, 4) of the moving joints (order `moving`) at
        `positions` (rad, same order): T_origin * Rot(axis, q)."""
        half = 0.5 * np.asarray(positions, dtype=float)
        rotation = np.concatenate([self._axis * np.sin(half)[:, None], np.cos(half)[:, None]], axis=1)
        return self._xyz, quat_multiply(self._quat, rotation)

    def link_poses(self, positions, base_xyz=(0.0, 0.0, 0.0), base_quat=(0.0, 0.0, 0.0, 1.0)
                   ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Every link's pose (position m, quaternion) with the root link at the base pose: the
        tree composed from the root, parent * joint (what a tf consumer computes)."""
        xyz, quat = self.moving_transforms(positions)
        joint_of = {j.child: (j.parent, j.xyz, j.quat) for j in self.fixed}
        joint_of.update({j.child: (j.parent, xyz[i], quat[i]) for i, j in enumerate(self.moving)})
        poses = {self.root: (np.asarray(base_xyz, dtype=float), np.asarray(base_quat, dtype=float))}

        def pose(link: str):
            if link not in poses:
                parent, t, q = joint_of[link]
                p_xyz, p_quat = pose(parent)
                poses[link] = (p_xyz + quat_rotate(p_quat, t), quat_multiply(p_quat, q))
            return poses[link]

        for link in self.links:
            pose(link)
        return poses


def quat_rotate(q: np.ndarray, v) -> np.ndarray:
    """v (3,) rotated by the unit quaternion q (x, y, z, w)."""
    u, w = np.asarray(q[:3]), q[3]
    v = np.asarray(v, dtype=float)
    return v + 2.0 * w * np.cross(u, v) + 2.0 * np.cross(u, np.cross(u, v))

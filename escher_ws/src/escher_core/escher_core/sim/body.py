"""The ESCHER body in PyBullet: joints by name, links and frames, and its state in the conventions
of Pinocchio (what every other module of escher_core uses).

Two PyBullet facts this module hides (docs/architecture.md, checked on this machine):
- `getBasePositionAndOrientation` and `resetBasePositionAndOrientation` use the base's INERTIAL
  (CoM) frame, not the URDF link frame `pelvis`: a base with inertial origin (0.1, 0, 0.2) loaded
  at (0, 0, 1) reports (0.1, 0, 1.2). `base_link_state()` and `set_base_link_pose()` convert with
  the inertial origin and rotation of `getDynamicsInfo(body, -1)[3:5]`.
- `getBaseVelocity` is the world velocity of that inertial origin; the pelvis origin moves at
  v_com - omega x r (r: pelvis origin -> inertial origin, world).
PyBullet also lists the fixed joints (sensor and contact frames) among its joints: everything here
is mapped by name.

State convention (Pinocchio free-flyer, the pelvis LINK frame): q = [p_world (3), quat x y z w (4),
joint angles (38)], v = [R^T v_world (3), R^T omega_world (3), joint rates (38)], joints in
`joint_names` order (URDF order, the same as Pinocchio's).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet as p

from escher_core.rotations import cross, matrix_to_quat, quat_to_matrix


class RobotBody:
    """The robot as loaded in one PyBullet client: joint and link maps, limits, cached state."""

    def __init__(self, client: int, urdf_path: str | Path):
        self.client = client
        self.robot = p.loadURDF(str(urdf_path), [0, 0, 1.0], flags=p.URDF_USE_INERTIA_FROM_FILE,
                                physicsClientId=client)
        self._map_joints()
        self.sensor_joints: list[int] = []   # fixed joints whose reactions joint_states() reads
        self._base_cache = None
        self._joint_cache = None

    def _map_joints(self) -> None:
        c = self.client
        self.revolute: list[int] = []
        self._fixed: dict[str, int] = {}
        self._link: dict[str, int] = {p.getBodyInfo(self.robot, physicsClientId=c)[0].decode(): -1}
        names, lo, hi, eff, vel = [], [], [], [], []
        for j in range(p.getNumJoints(self.robot, physicsClientId=c)):
            info = p.getJointInfo(self.robot, j, physicsClientId=c)
            name = info[1].decode()
            self._link[info[12].decode()] = j
            if info[2] == p.JOINT_REVOLUTE:
                self.revolute.append(j)
                names.append(name)
                lo.append(info[8]); hi.append(info[9]); eff.append(info[10]); vel.append(info[11])
            elif info[2] == p.JOINT_FIXED:
                self._fixed[name] = j
            else:
                raise ValueError(f"unexpected joint type {info[2]} of {name!r} in the URDF")
        self.joint_names: tuple[str, ...] = tuple(names)
        self.n_joints = len(names)
        self.position_limits = (np.array(lo), np.array(hi))  # rad
        self.effort_limits = np.array(eff)  # N*m
        self.velocity_limits = np.array(vel)  # rad/s
        self._index = {n: i for i, n in enumerate(names)}
        dyn = p.getDynamicsInfo(self.robot, -1, physicsClientId=c)
        self._base_com_local = np.asarray(dyn[3])  # inertial frame origin in the pelvis frame
        self._base_com_rot = quat_to_matrix(dyn[4])
        self._com_rot_identity = bool(np.allclose(self._base_com_rot, np.eye(3)))
        masses = [dyn[0]] + [p.getDynamicsInfo(self.robot, j, physicsClientId=c)[0]
                             for j in range(p.getNumJoints(self.robot, physicsClientId=c))]
        self.mass = float(np.array(masses).sum())  # kg

    # ------------------------------------------------------------------ lookups
    def joint_index(self, name: str) -> int:
        """Index of a revolute joint in `joint_names`; ValueError names the unknown joint."""
        try:
            return self._index[name]
        except KeyError:
            raise ValueError(f"unknown joint {name!r}; joints: {list(self.joint_names)}") from None

    def link_index(self, name: str) -> int:
        """PyBullet link index of a URDF link name or fixed-joint frame name (-1 = pelvis)."""
        if name in self._fixed:
            return self._fixed[name]
        if name in self._link:
            return self._link[name]
        raise ValueError(f"unknown link or frame {name!r}; links: {sorted(self._link)}, "
                         f"frames: {sorted(self._fixed)}")

    def frame_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """World position (m) and rotation matrix of a URDF link frame or fixed frame (l_sole ...)."""
        return self.link_pose(self.link_index(name))

    def link_pose(self, j: int) -> tuple[np.ndarray, np.ndarray]:
        """World position (m) and rotation matrix of the frame of PyBullet link `j` (-1: pelvis)."""
        if j == -1:
            q, _ = self.base_link_state()
            return q[:3].copy(), quat_to_matrix(q[3:7])
        ls = p.getLinkState(self.robot, j, computeForwardKinematics=1, physicsClientId=self.client)
        return np.asarray(ls[4]), quat_to_matrix(ls[5])

    # ------------------------------------------------------------------ state
    def invalidate(self) -> None:
        """Forget the per-tick caches of base and joint states (after any change of the physics)."""
        self._base_cache = None
        self._joint_cache = None

    def base_link_state(self) -> tuple[np.ndarray, np.ndarray]:
        """([pos, quat] of the pelvis link frame, [v_world, omega_world] of its origin).

        Cached until the next invalidate() (callers must not modify the arrays)."""
        if self._base_cache is None:
            self._base_cache = self._read_base_link_state()
        return self._base_cache

    def _read_base_link_state(self) -> tuple[np.ndarray, np.ndarray]:
        c = self.client
        pos_com, quat_com = p.getBasePositionAndOrientation(self.robot, physicsClientId=c)
        v_com, omega = p.getBaseVelocity(self.robot, physicsClientId=c)
        R_com = quat_to_matrix(quat_com)
        R = R_com @ self._base_com_rot.T
        r = R @ self._base_com_local  # link origin -> inertial origin, world
        pos = np.asarray(pos_com) - r
        omega = np.asarray(omega)
        v = np.asarray(v_com) - cross(omega, r)
        quat = np.asarray(quat_com) if self._com_rot_identity else matrix_to_quat(R)
        return np.concatenate([pos, quat]), np.concatenate([v, omega])

    def joint_states(self) -> tuple[np.ndarray, np.ndarray, list]:
        """(q, qdot) of the revolute joints and the reactions of `sensor_joints`, cached per tick."""
        if self._joint_cache is None:
            js = p.getJointStates(self.robot, self.revolute + self.sensor_joints,
                                  physicsClientId=self.client)
            n = self.n_joints
            q = np.fromiter((s[0] for s in js[:n]), float, n)
            qd = np.fromiter((s[1] for s in js[:n]), float, n)
            self._joint_cache = (q, qd, [s[2] for s in js[n:]])
        return self._joint_cache

    def pinocchio_state(self) -> tuple[np.ndarray, np.ndarray]:
        """(q, v) in the Pinocchio convention of the module docstring."""
        base_q, base_v = self.base_link_state()
        qj, vj, _ = self.joint_states()
        R = quat_to_matrix(base_q[3:7])
        v = np.concatenate([R.T @ base_v[:3], R.T @ base_v[3:], vj])
        return np.concatenate([base_q, qj]), v

    def set_base_link_pose(self, pos, quat) -> None:
        """Place the pelvis LINK frame (PyBullet's reset takes the inertial frame)."""
        R = quat_to_matrix(quat)
        com = np.asarray(pos) + R @ self._base_com_local
        q_com = matrix_to_quat(R @ self._base_com_rot)
        p.resetBasePositionAndOrientation(self.robot, com.tolist(), q_com.tolist(),
                                          physicsClientId=self.client)
        self.invalidate()

    def reset_joints(self, angles: np.ndarray) -> None:
        """Joint angles (rad, joint_names order), at rest."""
        for j, a in zip(self.revolute, angles):
            p.resetJointState(self.robot, j, float(a), 0.0, physicsClientId=self.client)
        self.invalidate()

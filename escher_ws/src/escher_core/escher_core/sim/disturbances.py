"""External pushes on the simulated robot, like Gazebo's apply_body_wrench: a world-frame force at
a link's frame origin and a world-frame torque, held for a duration (at least one physics step)."""
from __future__ import annotations

from enum import IntEnum

import numpy as np
import pybullet as p


class PushCode(IntEnum):
    """Why a push was answered as it was: the constants of escher_interfaces/srv/ApplyWrench.srv."""

    OK = 0
    UNKNOWN_LINK = 1      # no URDF link or frame of that name
    INVALID_WRENCH = 2    # a force or torque that is not 3 finite numbers, a duration not finite >= 0 s


class PushRefused(ValueError):
    """A push refused (nothing applied), with its code."""

    def __init__(self, code: PushCode, message: str) -> None:
        super().__init__(message)
        self.code = code


class Disturbances:
    """The pushes in progress on `body` (sim/body.py); apply() before each physics step."""

    def __init__(self, body, dt: float):
        self.body, self.dt = body, float(dt)
        self._wrenches: list[list] = []  # [link index, force, torque, steps left]

    def push(self, link: str, force, torque=(0.0, 0.0, 0.0), duration: float = 0.0) -> None:
        """Push `link` (a link or frame name) with `force` (N) and `torque` (N*m), world frame, for
        `duration` s. PushRefused (a ValueError with its PushCode) for an unknown link or a
        non-finite / wrong-shaped vector or duration; nothing is applied then."""
        try:
            j = self.body.link_index(link)
        except ValueError as err:
            raise PushRefused(PushCode.UNKNOWN_LINK, str(err)) from None
        f = np.asarray(force, dtype=float)
        t = np.asarray(torque, dtype=float)
        if f.shape != (3,) or t.shape != (3,) or not (np.all(np.isfinite(f)) and np.all(np.isfinite(t))):
            raise PushRefused(PushCode.INVALID_WRENCH, f"apply_wrench: force and torque must be 3 finite numbers "
                                                       f"each, got {force!r}, {torque!r}")
        if not (np.isfinite(duration) and duration >= 0):
            raise PushRefused(PushCode.INVALID_WRENCH, f"apply_wrench: duration must be >= 0 s, got {duration!r}")
        self._wrenches.append([j, f, t, max(1, int(round(duration / self.dt)))])

    def clear(self) -> None:
        self._wrenches.clear()

    def apply(self) -> None:
        """Apply every push in progress for the coming physics step."""
        c, robot = self.body.client, self.body.robot
        for w in self._wrenches:
            j, f, t, _ = w
            pos = self.body.link_pose(j)[0]   # the link frame's origin, world
            p.applyExternalForce(robot, j, f.tolist(), pos.tolist(), p.WORLD_FRAME, physicsClientId=c)
            if np.any(t):
                p.applyExternalTorque(robot, j, t.tolist(), p.WORLD_FRAME, physicsClientId=c)
            w[3] -= 1
        self._wrenches = [w for w in self._wrenches if w[3] > 0]

"""Look task (the attention machine's look state, thesis Table 3.1): the head's x axis turns to a
commanded point with the neck joints alone (neck_yaw, neck_pitch).

    e       = angle(x_head, d) * (x_head x d) / |x_head x d|     d: head origin -> target (world)
    alpha_d = K_p e - K_d omega_head                               (world, rad/s^2)

asked of the neck columns of the head frame's angular Jacobian (J_ang[:, neck] qdd_neck = alpha_d -
(J_dot v)_ang): the rest of the body keeps its own tasks. The error has no component along x_head,
so the two neck joints can cancel it within their limits. While a target is set the neck is released
from the posture task (posture.release). Weight weights.look, gains gains.look_kp, gains.look_kd.
"""
from __future__ import annotations

import math

import numpy as np

from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext
from escher_core.model.names import HEAD_FRAME, NECK_JOINTS
from escher_core.rotations import cross


def gaze_error(head_position, head_rotation, target) -> np.ndarray:
    """Rotation vector (rad, world) turning the head's x axis onto the direction to `target`."""
    x = np.asarray(head_rotation)[:, 0]
    d = np.asarray(target, dtype=float) - np.asarray(head_position)
    n = float(np.linalg.norm(d))
    if n < 1e-6:
        return np.zeros(3)
    d = d / n
    axis = cross(x, d)
    s, c = float(np.linalg.norm(axis)), float(x @ d)
    if s < 1e-12:
        return np.zeros(3)
    return axis * (math.atan2(s, c) / s)


class LookTask(Task):
    name = "look"

    def __init__(self, neck_cols: np.ndarray):
        self.cols = np.asarray(neck_cols)
        self.target: np.ndarray | None = None      # m, world; None: no target
        self.error = np.zeros(3)                   # last gaze error (rad, world)

    @classmethod
    def for_robot(cls, model, config) -> list["LookTask"]:
        return [cls(np.array([6 + model.joint_names.index(j) for j in NECK_JOINTS]))]

    def set(self, target) -> None:
        """Look at `target` (3,) m, world; None: no target."""
        if target is None:
            self.target = None
            return
        p = np.asarray(target, dtype=float).reshape(3)
        if not np.all(np.isfinite(p)):
            raise ValueError(f"look target must be 3 finite numbers (m, world), got {target!r}")
        self.target = p

    def columns(self, layout: QpLayout) -> np.ndarray:
        return self.cols

    def term(self, ctx: TaskContext) -> CostTerm | None:
        if self.target is None:
            return None
        g = ctx.config.gains
        p, R, J, jdot_v, vel = ctx.model.frame_motion(HEAD_FRAME)
        self.error = gaze_error(p, R, self.target)
        alpha = float(g.look_kp) * self.error - float(g.look_kd) * vel[3:]
        return CostTerm(self.cols, J[3:, self.cols], alpha - jdot_v[3:], float(ctx.config.weights.look))

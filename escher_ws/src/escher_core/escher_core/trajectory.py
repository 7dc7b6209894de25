"""Minimum-jerk blends and moves, written once: the CoM shifts, the posture moves (Freeze, Soft
Stop), the hand pose moves (Cartesian teleop), the swing feet and the walk's CoM height use them;
and the frame reference the swing-foot and hand-pose tasks track.

    p(s) = 10 s^3 - 15 s^4 + 6 s^5,  s = (t - t0) / T in [0, 1]   (zero rate and curvature at both ends)
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin


def min_jerk(s):
    """Minimum-jerk blend (p, dp/ds, d2p/ds2) for s in [0, 1] (clipped): 10s^3 - 15s^4 + 6s^5."""
    s = np.clip(s, 0.0, 1.0)
    return (10 * s**3 - 15 * s**4 + 6 * s**5, 30 * s**2 - 60 * s**3 + 30 * s**4,
            60 * s - 180 * s**2 + 120 * s**3)


class MinJerkMove:
    """A vector from `start` to `goal` over [t0, t0 + duration] (s) along the minimum-jerk blend;
    before t0 at start, after the end at goal. Any units: the call gives (value, rate, acceleration)."""

    def __init__(self, start, goal=None, t0: float = 0.0, duration: float = 0.0):
        self.start = np.array(start, dtype=float)
        self.goal = self.start.copy() if goal is None else np.array(goal, dtype=float)
        if self.goal.shape != self.start.shape:
            raise ValueError(f"a move needs start and goal of one shape, got {self.start.shape} and {self.goal.shape}")
        if not (np.all(np.isfinite(self.start)) and np.all(np.isfinite(self.goal))):
            raise ValueError("a move's start and goal must be finite")
        duration = float(duration)
        if not (np.isfinite(duration) and duration >= 0.0):
            raise ValueError(f"a move's duration must be >= 0 s, got {duration}")
        self.t0, self.duration = float(t0), duration

    @property
    def t_end(self) -> float:
        return self.t0 + self.duration

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        d = self.goal - self.start
        if self.duration <= 0.0 or t >= self.t_end:
            return self.goal.copy(), np.zeros_like(d), np.zeros_like(d)
        T = self.duration
        p, dp, ddp = min_jerk(max(0.0, (t - self.t0) / T))
        if t < self.t0:
            dp = ddp = 0.0
        return self.start + p * d, (dp / T) * d, (ddp / (T * T)) * d


@dataclass(frozen=True)
class FrameReference:
    """Where a frame of the robot (a sole, a palm) should be at one time: position (3,) m, velocity
    m/s, acceleration m/s^2, rotation (3, 3), angular velocity rad/s, angular acceleration rad/s^2,
    all in the world."""

    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    rotation: np.ndarray
    angular_velocity: np.ndarray
    angular_acceleration: np.ndarray


class PoseMove:
    """A frame from pose (p0, R0) to (p1, R1) over [t0, t0 + duration] (s): the position along the
    minimum-jerk blend, the rotation about the fixed axis of R1 R0^T by the same blend of its angle
    (R(t) = exp(p(s) log(R1 R0^T)) R0)."""

    def __init__(self, p0, R0, p1, R1, t0: float, duration: float):
        self.R0 = np.array(R0, dtype=float).reshape(3, 3)
        self.R1 = np.array(R1, dtype=float).reshape(3, 3)
        self.position = MinJerkMove(np.asarray(p0, dtype=float).reshape(3), np.asarray(p1, dtype=float).reshape(3),
                                    t0, duration)
        self.rotation_vector = pin.log3(self.R1 @ self.R0.T)        # world axis * angle (rad)
        self.angle = MinJerkMove(np.zeros(1), np.ones(1), t0, duration)

    @property
    def t_end(self) -> float:
        return self.position.t_end

    @property
    def goal(self) -> tuple[np.ndarray, np.ndarray]:
        return self.position.goal.copy(), self.R1.copy()

    def __call__(self, t: float) -> FrameReference:
        p, v, a = self.position(t)
        s, ds, dds = (float(x[0]) for x in self.angle(t))
        R = pin.exp3(s * self.rotation_vector) @ self.R0
        return FrameReference(p, v, a, R, ds * self.rotation_vector, dds * self.rotation_vector)

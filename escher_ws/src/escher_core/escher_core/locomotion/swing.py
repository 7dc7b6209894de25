"""Swing-foot trajectory: lift-off, clearance, touchdown with zero velocity and acceleration.

Over the swing time T (s = (t - t0) / T in [0, 1]):
- height  z(s) = z0 + (z1 - z0) p(s) + 64 h s^3 (1 - s)^3   (p the minimum-jerk blend; the bump
  peaks at h above the blend at s = 1/2 and has zero rate and curvature at both ends);
- x, y and yaw follow the minimum-jerk blend of a warped time u(s) = (s - lift) / (1 - lift - land)
  clipped to [0, 1], so the foot first rises straight up and ends coming straight down;
- roll and pitch stay zero (the sole parallel to the ground).
At s = 0 and s = 1 every rate and acceleration is zero.
"""
from __future__ import annotations

import numpy as np

from escher_core.rotations import rot_z, wrap_angle
from escher_core.trajectory import FrameReference, min_jerk


SwingSample = FrameReference     # the sole frame's reference at one time (world)


class SwingTrajectory:
    """The sole frame from `start` (x, y, z, yaw) to `end` over [t0, t0 + duration] (m, rad, s)."""

    def __init__(self, start, end, t0: float, duration: float, height: float = 0.06,
                 lift: float = 0.1, land: float = 0.15):
        self.start = np.asarray(start, dtype=float).reshape(4)
        self.end = np.asarray(end, dtype=float).reshape(4)
        if not (np.all(np.isfinite(self.start)) and np.all(np.isfinite(self.end))):
            raise ValueError("swing start and end must be finite (x, y, z, yaw)")
        if not (duration > 0.0 and height >= 0.0 and 0.0 <= lift and 0.0 <= land and lift + land < 0.9):
            raise ValueError(f"swing needs duration > 0 s, height >= 0 m and lift + land < 0.9 "
                             f"(fractions of the swing), got {duration}, {height}, {lift}, {land}")
        self.t0, self.duration, self.height = float(t0), float(duration), float(height)
        self.lift, self.land = float(lift), float(land)
        self.dyaw = wrap_angle(self.end[3] - self.start[3])

    @property
    def t1(self) -> float:
        return self.t0 + self.duration

    def __call__(self, t: float) -> SwingSample:
        T = self.duration
        s = float(np.clip((t - self.t0) / T, 0.0, 1.0))
        p, dp, ddp = min_jerk(s)
        z0, z1, h = self.start[2], self.end[2], self.height
        bump = 64.0 * h * s**3 * (1 - s)**3
        dbump = 64.0 * h * (3 * s**2 * (1 - s)**3 - 3 * s**3 * (1 - s)**2)
        ddbump = 64.0 * h * (6 * s * (1 - s)**3 - 18 * s**2 * (1 - s)**2 + 6 * s**3 * (1 - s))
        z = z0 + (z1 - z0) * p + bump
        zd = ((z1 - z0) * dp + dbump) / T
        zdd = ((z1 - z0) * ddp + ddbump) / (T * T)
        span = 1.0 - self.lift - self.land
        u = (s - self.lift) / span
        q, dq, ddq = min_jerk(u)
        if not (0.0 < u < 1.0):
            dq = ddq = 0.0
        Tu = T * span
        dxy = self.end[:2] - self.start[:2]
        xy = self.start[:2] + q * dxy
        vxy, axy = dq * dxy / Tu, ddq * dxy / (Tu * Tu)
        yaw = self.start[3] + q * self.dyaw
        wz, az = dq * self.dyaw / Tu, ddq * self.dyaw / (Tu * Tu)
        return SwingSample(np.array([xy[0], xy[1], z]), np.array([vxy[0], vxy[1], zd]),
                           np.array([axy[0], axy[1], zdd]), rot_z(yaw), np.array([0.0, 0.0, wz]),
                           np.array([0.0, 0.0, az]))

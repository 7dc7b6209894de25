"""Taring the eq. 5.3 hand force in the calibration second (beyond the thesis; issue 15).

What eq. 5.3 gets wrong by a constant on a real robot: each ankle F/T sensor's zero offset (a few
N per axis left of its last tare), the model's mass error (M g of the URDF is not the robot's
weight: 1 % of 77 kg is 7.6 N), the mass below each sensor. While the robot stands still on its
feet these add up to one constant force in the world. In the calibration second the hand holds
the setpoint [0, 0, F_N,d] (palm frame; F_T,d = 0), so

    tare = mean(f_static) + M mean(xdd_cog) - mean(R_palm f_setpoint)        (world, N)

with f_static = M (-g) - f_foot,l - f_foot,r the eq. 5.3 force without the acceleration term and
mean(xdd_cog) what the observer's CoG acceleration averages to over that second (the kinematic
CoM velocity's change over it: the IMU's bias is fixed so that its mean equals that one). After
the calibration the hand force is f_world - tare. The tare takes the controller's own tracking
error of that second for a sensor error (the estimate then reads F_T and F_N as the setpoint plus
their change since); the F/T drift after it (0.02 N/sqrt(s) per axis, about 0.1 N over a run) and
the sway stay.
"""
from __future__ import annotations

import numpy as np


class ForceTare:
    """Collects the calibration second's samples; `offset` (N, world) is 0 until `finish()`."""

    def __init__(self, mass: float, enabled: bool = True):
        self.mass, self.enabled = float(mass), bool(enabled)
        self.offset = np.zeros(3)
        self.calibrating = False
        self._sum = np.zeros(3)
        self._n = 0
        self._first: tuple[float, np.ndarray] | None = None
        self._last: tuple[float, np.ndarray] | None = None

    def start(self) -> None:
        """Begin a calibration (a disabled tare collects nothing and stays 0)."""
        self.calibrating = self.enabled
        self._sum, self._n, self._first, self._last = np.zeros(3), 0, None, None

    def add(self, t: float, static_force: np.ndarray, setpoint_world: np.ndarray, vcom: np.ndarray) -> None:
        """One calibration tick at sim time t (s): f_static (N, world), the hand setpoint in the
        world (N) and the CoM velocity (m/s, world)."""
        if not self.calibrating:
            return
        self._sum = self._sum + np.asarray(static_force, dtype=float) - np.asarray(setpoint_world, dtype=float)
        self._n += 1
        sample = (float(t), np.array(vcom, dtype=float))
        self._first = self._first or sample
        self._last = sample

    def finish(self) -> np.ndarray:
        """Fix the offset (N, world) from the collected ticks and return it."""
        if self.calibrating and self._n:
            (t0, v0), (t1, v1) = self._first, self._last
            mean_acceleration = (v1 - v0) / (t1 - t0) if t1 > t0 else np.zeros(3)
            self.offset = self._sum / self._n + self.mass * mean_acceleration
        self.calibrating = False
        return self.offset

"""Discrete filters for the estimator's sensor data (thesis 5.4.1).

Both are deterministic, stateful, and run once per sensor tick of period dt (s).
"""
from __future__ import annotations

import math

import numpy as np


class LowPass:
    """First-order low-pass y += alpha (x - y), alpha = dt / (dt + 1 / (2 pi f_c)); vector-valued.

    cutoff_hz <= 0 passes the input through unchanged.
    """

    def __init__(self, cutoff_hz: float, dt: float):
        if not (math.isfinite(cutoff_hz) and math.isfinite(dt) and dt > 0):
            raise ValueError(f"low-pass needs a finite cutoff and dt > 0, got cutoff={cutoff_hz} Hz dt={dt} s")
        self.alpha = 1.0 if cutoff_hz <= 0 else dt / (dt + 1.0 / (2.0 * math.pi * cutoff_hz))
        self.y: np.ndarray | None = None

    @staticmethod
    def ramp_lag(cutoff_hz: float) -> float:
        """s by which the filter's output trails a ramp input once settled: 1 / (2 pi f_c)
        (the discrete filter's steady state, dt (1 - alpha) / alpha); 0 when it passes through."""
        return 0.0 if cutoff_hz <= 0 else 1.0 / (2.0 * math.pi * cutoff_hz)

    def __call__(self, x) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        self.y = x.copy() if self.y is None else self.y + self.alpha * (x - self.y)
        return self.y


class RandomWalkKalman:
    """Per-axis Kalman filter of a signal modelled as a random walk (acceleration from the IMU).

    State a (m/s^2) per axis; process noise q = (jerk_std * dt)^2, measurement noise r =
    measurement_std^2. The gain converges to the steady-state Kalman gain: an optimal exponential
    smoother for that model.
    """

    def __init__(self, measurement_std: float, jerk_std: float, dt: float, dim: int = 3):
        if measurement_std <= 0 or jerk_std <= 0 or dt <= 0:
            raise ValueError("Kalman filter needs measurement_std > 0, jerk_std > 0 and dt > 0")
        self.r = measurement_std ** 2
        self.q = (jerk_std * dt) ** 2
        self.x: np.ndarray | None = None
        self.p = np.full(dim, self.r)

    def __call__(self, z) -> np.ndarray:
        z = np.asarray(z, dtype=float)
        if self.x is None:
            self.x = z.copy()
            return self.x
        self.p = self.p + self.q                 # predict (random walk)
        gain = self.p / (self.p + self.r)        # update
        self.x = self.x + gain * (z - self.x)
        self.p = (1.0 - gain) * self.p
        return self.x

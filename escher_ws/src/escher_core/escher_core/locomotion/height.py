"""CoM height over a walk and the time-varying DCM natural frequency omega(t) it implies.

Time-varying DCM (thesis eq. 3.3-3.5, Hopkins et al., refs [23, 58]): with the eCMP on the ground
(height z_g), the vertical CoM dynamics  z_dd = (omega^2 - omega_dot)(z - z_vrp)  with the VRP
z_vrp = z_g + g / (omega^2 - omega_dot) are exactly those of a point mass pushed from the eCMP when

    omega_dot = omega^2 - (z_dd + g) / (z - z_g)                 (a Riccati equation in omega)

Given the CoM height trajectory z(t), omega(t) follows by integrating this backwards in time from
its stationary value sqrt((z_dd + g) / (z - z_g)) at the end (backwards the equation is stable).
A constant height gives the constant omega = sqrt(g / dz) of the linear inverted pendulum.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from escher_core.trajectory import min_jerk

GRAVITY = 9.81   # m/s^2


@dataclass(frozen=True)
class HeightSegment:
    """A minimum-jerk change of the CoM height from z0 to z1 (m) over [t0, t1] (s)."""

    t0: float
    t1: float
    z0: float
    z1: float


class HeightPlan:
    """CoM height z(t) (m, world): constant between minimum-jerk segments (sorted, disjoint)."""

    def __init__(self, z_start: float, segments: list[HeightSegment] = ()):
        self.z_start = float(z_start)
        self.segments = sorted(segments, key=lambda s: s.t0)
        z = self.z_start
        for s in self.segments:
            if not (s.t1 > s.t0) or abs(s.z0 - z) > 1e-9:
                raise ValueError(f"height segment {s} must start at the previous height {z} and last > 0 s")
            z = s.z1

    def __call__(self, t):
        """(z, z_dot, z_ddot) at time(s) t (s): arrays of t's shape."""
        t = np.asarray(t, dtype=float)
        z = np.full(t.shape, self.z_start)
        zd, zdd = np.zeros(t.shape), np.zeros(t.shape)
        for s in self.segments:
            T = s.t1 - s.t0
            p, dp, ddp = min_jerk((t - s.t0) / T)
            inside = (t >= s.t0) & (t <= s.t1)
            z = np.where(t >= s.t0, s.z0 + p * (s.z1 - s.z0), z)
            zd = np.where(inside, dp * (s.z1 - s.z0) / T, zd)
            zdd = np.where(inside, ddp * (s.z1 - s.z0) / (T * T), zdd)
        return z, zd, zdd


def omega_profile(t: np.ndarray, height: HeightPlan, z_ground: float, g: float = GRAVITY):
    """omega(t) (1/s) and omega_dot(t) (1/s^2) on the uniform grid t (s), by RK4 backwards in time
    from the stationary value at the last sample (module docstring)."""
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError("omega_profile needs a time grid of at least 2 samples")
    dt = t[1] - t[0]

    def a(tt):
        z, _, zdd = height(tt)
        dz = z - z_ground
        if np.any(dz <= 0.05):
            raise ValueError(f"CoM height {float(np.min(dz)):.3f} m above the ground is too low for the DCM")
        return (zdd + g) / dz

    a_full = a(t)
    a_half = a(t[:-1] + dt / 2)        # the RK4 midpoints
    w = np.empty(t.size)
    w[-1] = np.sqrt(a_full[-1])
    for k in range(t.size - 1, 0, -1):   # one step of -dt: d omega / dt = omega^2 - a(t)
        wk, am = float(w[k]), float(a_half[k - 1])
        k1 = wk * wk - a_full[k]
        w2 = wk - dt / 2 * k1
        k2 = w2 * w2 - am
        w3 = wk - dt / 2 * k2
        k3 = w3 * w3 - am
        w4 = wk - dt * k3
        k4 = w4 * w4 - a_full[k - 1]
        w[k - 1] = wk - dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return w, w * w - a_full

"""The DCM / VRP reference over a footstep plan (Englsberger et al. 2015, with time-varying omega).

Stepwise solution. Phase j holds the eCMP r_j on the ground (the stance foot of step j; the last
phase the final stance point) from its switch time s_j to s_{j+1}. With the time-varying DCM
dynamics  xi_dot = sigma (xi - r),  sigma = omega - omega_dot / omega  (thesis eq. 3.5), a constant
r gives the closed form

    xi(t) - r = (xi(t_b) - r) * E(t, t_b),   E(t, t_b) = exp(-(W(t_b) - W(t))) * omega(t_b) / omega(t)

with W the time integral of omega (since integral of sigma = W - ln omega). The walk ends at rest on
the last point (xi = r_M), so the end-of-phase DCMs follow backwards:
e_{M-1} = r_M,  e_{j-1} = r_j + (e_j - r_j) E(s_j, s_{j+1})  (the closed-form backward recursion).

Double support. In each transfer window [a, b] (around a switch) the DCM is a cubic Hermite
polynomial between the stepwise DCM and its rate at a and b (the first window starts from the
measured DCM at rest), so xi, xi_dot and the VRP are continuous.

Vertical, VRP and CoM. xi_z = z + z_dot / omega from the height plan (height.py); the VRP is
r_vrp = xi - xi_dot / sigma (eq. 3.5 solved), so its horizontal part is the eCMP and its height
z_g + g / (omega^2 - omega_dot). The CoM follows the DCM: x_dot = omega (xi - x) (eq. 3.3),
integrated from the start; x_ddot = omega_dot (xi - x) + omega (xi_dot - x_dot).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from escher_core.locomotion.height import GRAVITY, HeightPlan, omega_profile

# columns of the sampled reference
_COLS = {"omega": slice(0, 1), "omega_dot": slice(1, 2), "xi": slice(2, 5), "xi_dot": slice(5, 8),
         "vrp": slice(8, 11), "com": slice(11, 14), "com_v": slice(14, 17), "com_a": slice(17, 20)}


@dataclass(frozen=True)
class DcmSample:
    """The reference at one time: omega (1/s), omega_dot (1/s^2), xi, xi_dot, vrp, com, com_v,
    com_a ((3,) m, m/s, m/s^2, world)."""

    t: float
    omega: float
    omega_dot: float
    xi: np.ndarray
    xi_dot: np.ndarray
    vrp: np.ndarray
    com: np.ndarray
    com_v: np.ndarray
    com_a: np.ndarray


class DcmPlan:
    """A DCM / VRP / CoM reference sampled every dt s from t0; held at its last sample after.

    `plan(t)` gives (com, com_v, com_a) like ComTrajectory, and `omega_at(t)` the time-varying
    (omega, omega_dot), which is what the controller's DCM task reads."""

    def __init__(self, t0: float, dt: float, data: np.ndarray, t_end: float):
        self.t0, self.dt, self.data = float(t0), float(dt), np.asarray(data, dtype=float)
        self.t_end = float(t_end)          # s: the DCM reaches its final point (at rest) here
        self.t_last = self.t0 + self.dt * (len(self.data) - 1)

    def shifted(self, t0: float) -> "DcmPlan":
        """The same reference starting at t0 (s) instead."""
        return DcmPlan(t0, self.dt, self.data, self.t_end - self.t0 + t0)

    def _row(self, t: float) -> np.ndarray:
        x = (t - self.t0) / self.dt
        if x <= 0.0:
            return self.data[0]
        k = int(x)
        if k >= len(self.data) - 1:
            return self.data[-1]
        f = x - k
        return (1.0 - f) * self.data[k] + f * self.data[k + 1]

    def sample(self, t: float) -> DcmSample:
        r = self._row(t)
        return DcmSample(float(t), float(r[0]), float(r[1]), *(r[_COLS[c]].copy() for c in
                         ("xi", "xi_dot", "vrp", "com", "com_v", "com_a")))

    def __call__(self, t: float):
        r = self._row(t)
        return r[11:14].copy(), r[14:17].copy(), r[17:20].copy()

    def omega_at(self, t: float) -> tuple[float, float]:
        r = self._row(t)
        return float(r[0]), float(r[1])

    @property
    def target(self) -> np.ndarray:
        """The CoM at the end of the reference (m, world)."""
        return self.data[-1, 11:14].copy()

    def column(self, name: str) -> np.ndarray:
        """One quantity over the whole grid ((K,) or (K, 3))."""
        c = self.data[:, _COLS[name]]
        return c[:, 0] if c.shape[1] == 1 else c

    @property
    def times(self) -> np.ndarray:
        return self.t0 + self.dt * np.arange(len(self.data))


def _hermite(t, a, b, pa, va, pb, vb):
    """Cubic Hermite (position, rate) on t in [a, b] between (pa, va) and (pb, vb), per column."""
    T = b - a
    s = ((t - a) / T)[:, None]
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
    d00, d10, d01, d11 = (6 * s**2 - 6 * s) / T, 3 * s**2 - 4 * s + 1, (-6 * s**2 + 6 * s) / T, 3 * s**2 - 2 * s
    p = h00 * pa + h10 * T * va + h01 * pb + h11 * T * vb
    v = d00 * pa + d10 * va + d01 * pb + d11 * vb
    return p, v


def plan_dcm(points, switches, windows, com0, height: HeightPlan, z_ground: float,
             dt: float = 1e-3, tail: float = 3.0, g: float = GRAVITY) -> DcmPlan:
    """The reference from t = 0 (module docstring).

    points: (M, 2) eCMPs r_1..r_M (m, world x-y); switches: (M-1,) times s_2..s_M (s) at which
    phase j hands over to j+1; windows: [(a, b), ...] transfer intervals (s), the first starting at
    0; com0: the CoM at rest at t = 0 (m, world); height: the CoM height plan; z_ground: eCMP
    height (m); tail: s of reference after the last window (the CoM settling on the final point)."""
    r = np.asarray(points, dtype=float).reshape(-1, 2)
    s = np.asarray(switches, dtype=float).reshape(-1)
    M = len(r)
    if M < 1 or len(s) != M - 1 or np.any(np.diff(s) <= 0):
        raise ValueError(f"plan_dcm: {M} points need {M - 1} increasing switch times, got {s}")
    if not windows or windows[0][0] != 0.0 or any(b <= a for a, b in windows):
        raise ValueError(f"plan_dcm: windows must be intervals (a < b), the first from 0, got {windows}")
    t_end = float(windows[-1][1])
    t = dt * np.arange(int(np.ceil((t_end + tail) / dt)) + 1)
    w, wd = omega_profile(t, height, z_ground, g)
    sigma = w - wd / w
    W = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * dt)])   # integral of omega

    def E(ta, tb):                                                        # xi(ta) - r = (xi(tb) - r) E
        return np.exp(-(np.interp(tb, t, W) - np.interp(ta, t, W))) * np.interp(tb, t, w) / np.interp(ta, t, w)

    # end-of-phase DCMs, backwards: e[j] is the DCM at the end of phase j (index 0..M-2)
    e = np.zeros((max(M - 1, 0), 2))
    if M > 1:
        e[M - 2] = r[M - 1]
        for j in range(M - 2, 0, -1):
            e[j - 1] = r[j] + (e[j] - r[j]) * E(s[j - 1], s[j])
    phase = np.searchsorted(s, t, side="right")          # 0..M-1
    xi = np.tile(r[M - 1], (t.size, 1))
    for j in range(M - 1):
        m = phase == j
        if np.any(m):
            xi[m] = r[j] + (e[j] - r[j]) * E(t[m], s[j])[:, None]
    xi_dot = sigma[:, None] * (xi - r[phase])
    c0 = np.asarray(com0, dtype=float)
    for k, (a, b) in enumerate(windows):
        m = (t >= a) & (t <= b)
        ia, ib = int(round(a / dt)), min(int(round(b / dt)), t.size - 1)
        pa, va = (c0[:2], np.zeros(2)) if k == 0 else (xi[ia].copy(), xi_dot[ia].copy())
        xi[m], xi_dot[m] = _hermite(t[m], a, b, pa, va, xi[ib].copy(), xi_dot[ib].copy())
    z, zd, zdd = height(t)
    xi3 = np.column_stack([xi, z + zd / w])
    xid3 = np.column_stack([xi_dot, zd + zdd / w - zd * wd / (w * w)])
    vrp = xi3 - xid3 / sigma[:, None]
    # CoM from the DCM: x_dot = omega (xi - x), exact for omega and xi constant over each step
    com = np.empty((t.size, 2))
    com[0] = c0[:2]
    decay = np.exp(-0.5 * (w[1:] + w[:-1]) * dt)
    xm = 0.5 * (xi[1:] + xi[:-1])
    for k in range(t.size - 1):
        com[k + 1] = xm[k] + (com[k] - xm[k]) * decay[k]
    com_v = w[:, None] * (xi - com)
    com_a = wd[:, None] * (xi - com) + w[:, None] * (xi_dot - com_v)
    data = np.column_stack([w, wd, xi3, xid3, vrp, np.column_stack([com, z]),
                            np.column_stack([com_v, zd]), np.column_stack([com_a, zdd])])
    return DcmPlan(0.0, dt, data, t_end)

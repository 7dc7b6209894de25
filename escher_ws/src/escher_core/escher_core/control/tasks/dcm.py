"""Time-varying DCM tracking through the VRP, as a linear momentum rate task (eq. 3.2-3.5).

    xi       = x_com + xdot_com / omega                         (eq. 3.3)
    xi_dot_d = xi_ref_dot - K_xi (xi - xi_ref)                  (DCM feedback)
    r_vrp    = xi - xi_dot_d / (omega - omega_dot / omega)      (eq. 3.5 solved for the VRP)
    ldot_d   = m (omega^2 - omega_dot) (x_com - r_vrp)          (eq. 3.4 solved for ldot)

The task asks A_lin qdd + (A_dot v)_lin = ldot_d, scaled by 1/m (so its units are m/s^2).
The reference is a CoM trajectory: a hold, or a minimum-jerk shift to a target over a duration.
"""
from __future__ import annotations

import numpy as np

from escher_core.control.tasks.base import CostTerm, QpLayout


def dcm(com: np.ndarray, vcom: np.ndarray, omega: float) -> np.ndarray:
    """Divergent component of motion xi (m), eq. 3.3."""
    return np.asarray(com) + np.asarray(vcom) / omega


def vrp(com: np.ndarray, ldot: np.ndarray, mass: float, omega: float, omega_dot: float = 0.0) -> np.ndarray:
    """Virtual repellent point (m) of linear momentum rate ldot (N), eq. 3.4."""
    return np.asarray(com) - np.asarray(ldot) / (mass * (omega * omega - omega_dot))


class ComTrajectory:
    """CoM reference: constant, or a minimum-jerk move from start to target over [t0, t0 + T]."""

    def __init__(self, position: np.ndarray, t0: float = 0.0):
        self.start = np.array(position, dtype=float)
        self.target = self.start.copy()
        self.t0, self.duration = float(t0), 0.0

    def move_to(self, target: np.ndarray, t0: float, duration: float, current: np.ndarray) -> None:
        if duration < 0.0 or not np.isfinite(duration):
            raise ValueError(f"CoM move duration must be >= 0 s, got {duration}")
        target = np.asarray(target, dtype=float)
        if target.shape != (3,) or not np.all(np.isfinite(target)):
            raise ValueError(f"CoM target must be 3 finite numbers (m, world), got {target!r}")
        self.start = np.array(current, dtype=float)
        self.target = target.copy()
        self.t0, self.duration = float(t0), float(duration)

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(position, velocity, acceleration) of the reference at time t (s)."""
        d = self.target - self.start
        if self.duration <= 0.0 or t >= self.t0 + self.duration:
            return self.target.copy(), np.zeros(3), np.zeros(3)
        s = max(0.0, (t - self.t0) / self.duration)
        T = self.duration
        p = 10 * s**3 - 15 * s**4 + 6 * s**5
        dp = (30 * s**2 - 60 * s**3 + 30 * s**4) / T
        ddp = (60 * s - 180 * s**2 + 120 * s**3) / (T * T)
        return self.start + p * d, dp * d, ddp * d


class DcmTask:
    """Linear momentum rate from time-varying DCM / VRP control."""

    def __init__(self, weight: float, k_xi: float, k_xi_z: float, omega: float):
        if omega <= 0.0:
            raise ValueError(f"DCM natural frequency omega must be > 0 (1/s), got {omega}")
        self.weight = float(weight)
        self.k = np.array([k_xi, k_xi, k_xi_z], dtype=float)
        self.omega = float(omega)
        self.omega_dot = 0.0
        self.reference: ComTrajectory | None = None
        # last values (for the status topic)
        self.xi = np.zeros(3)
        self.xi_ref = np.zeros(3)
        self.r_vrp = np.zeros(3)
        self.ldot_des = np.zeros(3)

    def columns(self, layout: QpLayout) -> np.ndarray:
        return layout.qdd_cols

    def term(self, model, layout: QpLayout, t: float) -> CostTerm:
        w, wd = self.omega, self.omega_dot
        c_ref, cd_ref, cdd_ref = self.reference(t)
        self.xi_ref = c_ref + cd_ref / w
        xi_ref_dot = cd_ref + cdd_ref / w
        self.xi = dcm(model.com, model.vcom, w)
        xi_dot_des = xi_ref_dot - self.k * (self.xi - self.xi_ref)
        self.r_vrp = self.xi - xi_dot_des / (w - wd / w)
        self.ldot_des = model.mass * (w * w - wd) * (model.com - self.r_vrp)
        inv_m = 1.0 / model.mass
        return CostTerm(layout.qdd_cols, model.A[0:3] * inv_m,
                        (self.ldot_des - model.Adot_v[0:3]) * inv_m, self.weight)

"""The divergent component of motion, written once (thesis eq. 3.2-3.5): the controller's DCM task
and the motion manager's support checks (fall detection, the stable-stand check) use these.

    omega = sqrt(g / h)                         (linear inverted pendulum, h = CoM height above the support)
    xi    = x_com + xdot_com / omega            (eq. 3.3)
    r_vrp = x_com - ldot / (m (omega^2 - omega_dot))   (eq. 3.4)
"""
from __future__ import annotations

import math

import numpy as np

GRAVITY = 9.81          # m/s^2
# m: below this CoM height above the support the pendulum model says nothing useful (ESCHER's CoM is
# 1.0 m up standing and 0.76 m crouched at the table); omega() refuses it
MIN_COM_HEIGHT = 0.2


def omega(com_height: float, gravity: float = GRAVITY) -> float:
    """Natural frequency (1/s) of the linear inverted pendulum of CoM height `com_height` (m above
    the support). ValueError below MIN_COM_HEIGHT or for a non-finite height."""
    h = float(com_height)
    if not (math.isfinite(h) and h >= MIN_COM_HEIGHT):
        raise ValueError(f"CoM height above the support must be >= {MIN_COM_HEIGHT} m for the DCM, "
                         f"got {h:.4f} m")
    return math.sqrt(gravity / h)


def dcm(com, vcom, omega: float) -> np.ndarray:
    """Divergent component of motion xi (m), eq. 3.3, of CoM position (m) and velocity (m/s)."""
    return np.asarray(com) + np.asarray(vcom) / omega


def vrp(com, ldot, mass: float, omega: float, omega_dot: float = 0.0) -> np.ndarray:
    """Virtual repellent point (m) of linear momentum rate ldot (N), eq. 3.4."""
    return np.asarray(com) - np.asarray(ldot) / (mass * (omega * omega - omega_dot))

"""Joint hold (stand-prep): the joint PD that holds ESCHER in a posture while no controller commands,
what the comms manager applies until the momentum controller takes over.

    tau = clip(tau_ff + Kp (q_ref - q) - Kd qdot, -tau_max, tau_max)     (N*m)

tau_ff is 0 for stand-prep; for the hold after a controller went away, q_ref is the posture and
tau_ff the command at that moment (the comms manager's fallback, issue 18).

Gains by joint-name part (N*m/rad, N*m*s/rad). The legs must be stiff: the standing robot is an
inverted pendulum (m g h = 755 N*m/rad) on hip, knee and ankle in series. Damping is bounded by the
explicit PD at 1 kHz on the light feet (ankle Kd 150 goes unstable). The light upper-body joints are
capped so the explicit PD stays stable at the time step dt: Kd <= 0.3 M_ii / dt,
Kp <= 0.05 M_ii / dt^2 (M_ii: the joint's diagonal of the joint-space inertia in the hold posture,
from Pinocchio). The leg joints are not capped by M_ii: standing, their load is the whole body above
the foot; below 1 kHz they are softened (measured: standing at 500 Hz needs Kd scaled with the
rate; 500-4000 Hz checked).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin

from escher_core.model.names import leg_mask

GAINS = {
    "hip_yaw": (2000.0, 40.0), "hip_roll": (5000.0, 100.0), "hip_pitch": (5000.0, 100.0),
    "knee": (5000.0, 100.0), "ankle_pitch": (5000.0, 50.0), "ankle_roll": (5000.0, 50.0),
    "torso": (2500.0, 50.0), "neck": (40.0, 2.0), "lidar_roll": (5.0, 0.1),
    "shoulder": (150.0, 3.0), "elbow": (100.0, 2.0), "wrist": (30.0, 0.3),
    "finger": (2.0, 0.01), "thumb": (2.0, 0.01),
}


def joint_gain(name: str) -> tuple[float, float]:
    """(Kp, Kd) of the joint named `name` from GAINS; KeyError for a joint no entry covers."""
    for key, g in GAINS.items():
        if key in name:
            return g
    raise KeyError(name)


class JointHold:
    """The stand-prep PD of `joint_names` (URDF order) at time step `dt` s, holding `target` (rad)."""

    def __init__(self, model: pin.Model, joint_names, target: np.ndarray, effort_limits: np.ndarray,
                 dt: float):
        """model: the Pinocchio free-flyer model of the same URDF (same joint order)."""
        self.joint_names = tuple(joint_names)
        self.target = np.asarray(target, dtype=float)
        self.effort_limits = np.asarray(effort_limits, dtype=float)
        gains = np.array([joint_gain(n) for n in self.joint_names])
        q = pin.neutral(model)
        q[7:] = self.target  # same joint order (tests/core/model/test_description.py)
        m_ii = np.diag(pin.crba(model, model.createData(), q))[6:]
        legs = leg_mask(self.joint_names)
        slow = min(1.0, 1e-3 / dt)
        self.kp = np.where(legs, gains[:, 0] * np.sqrt(slow), np.minimum(gains[:, 0], 0.05 * m_ii / dt**2))
        self.kd = np.where(legs, gains[:, 1] * slow, np.minimum(gains[:, 1], 0.3 * m_ii / dt))

    def efforts(self, q: np.ndarray, qd: np.ndarray, target: np.ndarray | None = None,
                feedforward: np.ndarray | None = None) -> np.ndarray:
        """Efforts (N*m) holding `target` (default: the hold target) at joint angles q, rates qd,
        with `feedforward` (N*m) added before the clamp (the last command of a controller that
        went away: the switch to the hold is then continuous)."""
        q_ref = self.target if target is None else target
        tau = self.kp * (q_ref - q) - self.kd * qd
        if feedforward is not None:
            tau = tau + feedforward
        return np.clip(tau, -self.effort_limits, self.effort_limits)

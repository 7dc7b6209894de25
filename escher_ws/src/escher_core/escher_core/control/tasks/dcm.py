"""Time-varying DCM tracking through the VRP, as a linear momentum rate task (eq. 3.2-3.5).

    xi       = x_com + xdot_com / omega                         (eq. 3.3)
    xi_dot_d = xi_ref_dot - K_xi (xi - xi_ref)                  (DCM feedback)
    r_vrp    = xi - xi_dot_d / (omega - omega_dot / omega)      (eq. 3.5 solved for the VRP)
    ldot_d   = m (omega^2 - omega_dot) (x_com - r_vrp)          (eq. 3.4 solved for ldot)

The task asks A_lin qdd + (A_dot v)_lin = ldot_d, scaled by 1/m (so its units are m/s^2).
The reference is a CoM trajectory: a hold, or a minimum-jerk shift to a target over a duration,
or a walk's DCM plan (escher_core.locomotion.dcm_plan.DcmPlan), which also gives the time-varying
omega(t), omega_dot(t) (`omega_at`). Otherwise omega is dcm.omega of the config, or (0) the
pendulum frequency of the CoM height above the feet at the handover (escher_core.dcm.omega).
Weights and gains: weights.momentum_linear, dcm.k_xi, dcm.k_xi_z.
"""
from __future__ import annotations

import numpy as np

from escher_core import dcm as lip
from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext
from escher_core.model.names import FEET
from escher_core.trajectory import MinJerkMove


class ComTrajectory(MinJerkMove):
    """CoM reference: constant, or a minimum-jerk move from start to target over [t0, t0 + T]."""

    def __init__(self, position: np.ndarray, t0: float = 0.0):
        super().__init__(position, None, t0, 0.0)

    @property
    def target(self) -> np.ndarray:
        return self.goal

    def move_to(self, target: np.ndarray, t0: float, duration: float, current: np.ndarray) -> None:
        if duration < 0.0 or not np.isfinite(duration):
            raise ValueError(f"CoM move duration must be >= 0 s, got {duration}")
        target = np.asarray(target, dtype=float)
        if target.shape != (3,) or not np.all(np.isfinite(target)):
            raise ValueError(f"CoM target must be 3 finite numbers (m, world), got {target!r}")
        MinJerkMove.__init__(self, current, target, t0, duration)


class DcmTask(Task):
    """Linear momentum rate from time-varying DCM / VRP control (thesis 3.3)."""

    name = "dcm"

    def __init__(self):
        self.omega = 0.0                 # 1/s, set at activate()
        self.omega_dot = 0.0
        self.reference: ComTrajectory | None = None
        # last values (for the status topic)
        self.xi = np.zeros(3)
        self.xi_ref = np.zeros(3)
        self.r_vrp = np.zeros(3)
        self.c_ref = np.zeros(3)
        self.vrp_ref = np.zeros(3)
        self.ldot_des = np.zeros(3)

    def activate(self, ctx: TaskContext) -> None:
        """Hold the current CoM; omega from the config or the CoM height above the feet."""
        m, cfg = ctx.model, ctx.config
        w = cfg.dcm.omega
        if w <= 0.0:
            feet_z = sum(m.contact_pose[f][0][2] for f in FEET) / len(FEET)
            w = lip.omega(m.com[2] - feet_z, -m.gravity[2])
        self.omega, self.omega_dot = float(w), 0.0
        self.reference = ComTrajectory(m.com.copy(), ctx.t)

    def move_to(self, target, t: float, duration: float) -> None:
        """Minimum-jerk shift of the CoM reference to `target` (m, world) over `duration` s from t."""
        if self.reference is None:
            raise RuntimeError("controller is not active yet: call activate() or step() first")
        c_now, _, _ = self.reference(t)
        if not isinstance(self.reference, ComTrajectory):       # after a walk: hold from here
            self.reference = ComTrajectory(c_now, t)
        self.reference.move_to(target, t, duration, c_now)

    def follow(self, plan, t: float) -> None:
        """Track a walk's DCM plan (a DcmPlan in controller time); None: hold the plan's CoM
        reference of time t (s) from now on."""
        if self.reference is None:
            raise RuntimeError("controller is not active yet: call activate() or step() first")
        if plan is not None:
            self.reference = plan
        elif not isinstance(self.reference, ComTrajectory):
            c_now, _, _ = self.reference(t)
            self.reference = ComTrajectory(c_now, t)

    def columns(self, layout: QpLayout) -> np.ndarray:
        return layout.qdd_cols

    def term(self, ctx: TaskContext) -> CostTerm:
        model, cfg = ctx.model, ctx.config
        omega_at = getattr(self.reference, "omega_at", None)     # a walk's time-varying omega(t)
        if omega_at is not None:
            self.omega, self.omega_dot = omega_at(ctx.t)
        w, wd = self.omega, self.omega_dot
        k = np.array([cfg.dcm.k_xi, cfg.dcm.k_xi, cfg.dcm.k_xi_z], dtype=float)
        c_ref, cd_ref, cdd_ref = self.reference(ctx.t)
        self.xi_ref = c_ref + cd_ref / w
        xi_ref_dot = cd_ref + cdd_ref / w - cd_ref * wd / (w * w)     # d/dt of eq. 3.3
        self.xi = lip.dcm(model.com, model.vcom, w)
        xi_dot_des = xi_ref_dot - k * (self.xi - self.xi_ref)
        self.c_ref = c_ref
        self.vrp_ref = self.xi_ref - xi_ref_dot / (w - wd / w)
        self.r_vrp = self.xi - xi_dot_des / (w - wd / w)
        self.ldot_des = model.mass * (w * w - wd) * (model.com - self.r_vrp)
        inv_m = 1.0 / model.mass
        return CostTerm(ctx.layout.qdd_cols, model.A[0:3] * inv_m,
                        (self.ldot_des - model.Adot_v[0:3]) * inv_m, float(cfg.weights.momentum_linear))

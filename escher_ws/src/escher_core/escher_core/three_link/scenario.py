"""The three-link friction estimation of thesis Section 5.3 (Table 5.1, Figures 5.4-5.6).

The arm presses its end effector on the wall with F_N,d (a 1 s preload ramps it in), then Algorithm 1
raises the tangential setpoint by k every period; the force Algorithm 1 sees is inferred from the base
sensor and the arm's dynamics each tick (ThreeLinkModel.end_effector_force), never from ground truth.
Ground truth is recorded beside it only for the report and the plots.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from escher_core.estimation.algorithm1 import FrictionApproximation, FrictionResult
from escher_core.three_link.arm_model import ThreeLinkModel
from escher_core.three_link.controller import EndEffectorForceController
from escher_core.three_link.world import WALL_NORMAL, WALL_TANGENT, ThreeLinkWorld

PRELOAD = 1.0          # s of pure normal force before Algorithm 1 starts (ramped in over RAMP)
RAMP = 0.3             # s
MAX_EXCURSION = 0.3    # m of tip travel along the wall after which the run is stopped ("workspace")
DEFAULT_TIMEOUT = 600.0  # s of Algorithm 1 time

# Thesis Table 5.1 (k per the text: 0.10, 0.20, 0.55 N; the table's 0.01/0.02 are misprints)
TABLE_5_1 = tuple(
    {"simulation": sim, "normal_force": fn, "step": k, "mu_s": mus, "mu_k": muk, "thesis_mu_s": th}
    for sim, fn, mus, muk, ks in (
        ("I", 5.0, 0.36125, 0.19125, ((0.10, 0.360), (0.20, 0.360), (0.55, 0.330))),
        ("II", 20.0, 0.36125, 0.19125, ((0.10, 0.360), (0.20, 0.360), (0.55, 0.358))),
        ("III", 5.0, 0.30020, 0.25001, ((0.10, 0.300), (0.20, 0.280), (0.55, 0.250))))
    for k, th in ks)


def _coefficient(name: str, value, *, positive: bool) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x) or (x <= 0.0 if positive else x < 0.0):
        raise ValueError(f"{name} must be finite and {'> 0' if positive else '>= 0'}, got {value!r}")
    return x


@dataclass
class ThreeLinkRun:
    mu_s: float
    mu_k: float
    normal_force: float
    step: float
    period: float
    result: FrictionResult
    wall_time: float                       # s of computer time for the run
    trace: dict = field(repr=False)        # per-tick arrays: t, f_t_desired, f_t, f_n, f_t_true, ...

    @property
    def error_percent(self) -> float:
        return (self.result.mu_s - self.mu_s) / self.mu_s * 100.0

    def summary(self) -> dict:
        r = self.result
        m = r.measurements
        return {
            "mu_s_estimate": r.mu_s, "mu_s_true": self.mu_s, "mu_k_true": self.mu_k,
            "error_percent": self.error_percent, "f_t_max": r.f_t_max, "f_n_at_max": r.f_n_at_max,
            "t_max_s": r.t_max - PRELOAD, "duration_s": r.duration, "slip_detected": r.slip_detected,
            "reason": r.reason, "normal_force": self.normal_force, "step": self.step,
            "period": self.period, "periods": len(m), "stick_limit": self.mu_s * self.normal_force,
            "max_inference_error": self.max_inference_error(), "wall_time_s": self.wall_time,
        }

    def max_inference_error(self) -> float:
        """Largest |inferred - true| force component (N) over the end-of-period measurements."""
        tr = self.trace
        idx = np.searchsorted(tr["t"], [mm.t for mm in self.result.measurements])
        idx = idx[idx < len(tr["t"])]
        if not len(idx):
            return math.nan
        return float(max(np.max(np.abs(tr["f_t"][idx] - tr["f_t_true"][idx])),
                         np.max(np.abs(tr["f_n"][idx] - tr["f_n_true"][idx]))))


def run_three_link(mu_s: float, mu_k: float, normal_force: float, step: float,
                   period: float = 1.0, hold_time: float = 0.0, timeout: float | None = None,
                   physics_rate: float = 1000.0, fine_step: float | None = None) -> ThreeLinkRun:
    """Simulate one Algorithm 1 run on the wall (SI units). Bad arguments raise ValueError naming
    the argument (mu_s > 0, 0 <= mu_k <= mu_s, normal_force > 0, step > 0, period > 0,
    0 < fine_step < step: the coarse-to-fine second pass, escher_core.estimation.algorithm1)."""
    mu_s = _coefficient("mu_s", mu_s, positive=True)
    mu_k = _coefficient("mu_k", mu_k, positive=False)
    if mu_k > mu_s:
        raise ValueError(f"mu_k ({mu_k}) must not exceed mu_s ({mu_s})")
    est = FrictionApproximation(normal_force, step, period=period, hold_time=hold_time,
                                timeout=DEFAULT_TIMEOUT if timeout is None else timeout,
                                t0=PRELOAD, fine_step=fine_step)
    wall_start = time.perf_counter()
    model = ThreeLinkModel()
    with ThreeLinkWorld(mu_s, mu_k, physics_rate=physics_rate) as world:
        ctrl = EndEffectorForceController(model, world.q_initial, -WALL_NORMAL, WALL_TANGENT)
        dt = world.dt
        tip0 = model.tip_position(world.q_initial)
        rec = {k: [] for k in ("t", "f_t_desired", "f_t", "f_n", "f_t_true", "f_n_true",
                               "sliding")}
        q, v = world.joint_state()
        while not est.done:
            t = world.time
            if t < PRELOAD - 1e-9:
                f_n_d, f_t_d = est.normal_setpoint * min(1.0, t / RAMP), 0.0
            else:
                f_n_d, f_t_d = est.normal_setpoint, est.setpoint
            world.step(ctrl.torques(q, v, f_n_d, f_t_d))
            q1, v1 = world.joint_state()
            # eq. 5.3 analogue: the end-effector force from the base sensor and the arm's dynamics
            f_e = model.end_effector_force(world.base_force(), q, v, (v1 - v) / dt)
            f_n, f_t = float(f_e @ -WALL_NORMAL), float(f_e @ WALL_TANGENT)
            t1 = world.time
            truth = world.ground_truth()
            for key, val in (("t", t1), ("f_t_desired", f_t_d), ("f_t", f_t), ("f_n", f_n),
                             ("f_t_true", truth["f_t"]), ("f_n_true", truth["f_n"]),
                             ("sliding", truth["sliding"])):
                rec[key].append(val)
            est.update(t1, f_t, f_n)
            q, v = q1, v1
            # the robot's own safety stop: its tip (forward kinematics) has travelled too far
            if not est.done and np.linalg.norm(model.tip_position(q) - tip0) > MAX_EXCURSION:
                est.stop(t1, "workspace")
    trace = {k: np.asarray(val) for k, val in rec.items()}
    return ThreeLinkRun(mu_s, mu_k, float(normal_force), float(step), float(period), est.result,
                        time.perf_counter() - wall_start, trace)


def run_table(progress=None, physics_rate: float = 1000.0) -> list[tuple[dict, ThreeLinkRun]]:
    """The nine cases of Table 5.1; progress(i, n, row, run) is called after each."""
    out = []
    for i, row in enumerate(TABLE_5_1, 1):
        run = run_three_link(row["mu_s"], row["mu_k"], row["normal_force"], row["step"],
                             physics_rate=physics_rate)
        out.append((row, run))
        if progress is not None:
            progress(i, len(TABLE_5_1), row, run)
    return out

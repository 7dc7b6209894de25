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

from escher_core.estimation import check_method
from escher_core.estimation.algorithm1 import FrictionApproximation, FrictionResult
from escher_core.estimation.fast import FastEstimation
from escher_core.three_link.arm_model import ThreeLinkModel
from escher_core.three_link.controller import EndEffectorForceController
from escher_core.three_link.world import WALL_NORMAL, WALL_TANGENT, ThreeLinkWorld

PRELOAD = 1.0          # s of pure normal force before Algorithm 1 starts (ramped in over RAMP)
RAMP = 0.3             # s
MAX_EXCURSION = 0.3    # m of tip travel along the wall after which the run is stopped ("workspace")
DEFAULT_TIMEOUT = 600.0  # s of Algorithm 1 time
FAST_RATE_PER_NEWTON = 0.5   # 1/s: the fast method's default ramp, rate = this x F_N,d (mu rises 0.5/s)

# Thesis Table 5.1 (k per the text: 0.10, 0.20, 0.55 N; the table's 0.01/0.02 are misprints)
TABLE_5_1 = tuple(
    {"simulation": sim, "normal_force": fn, "step": k, "mu_s": mus, "mu_k": muk, "thesis_mu_s": th}
    for sim, fn, mus, muk, ks in (
        ("I", 5.0, 0.36125, 0.19125, ((0.10, 0.360), (0.20, 0.360), (0.55, 0.330))),
        ("II", 20.0, 0.36125, 0.19125, ((0.10, 0.360), (0.20, 0.360), (0.55, 0.358))),
        ("III", 5.0, 0.30020, 0.25001, ((0.10, 0.300), (0.20, 0.280), (0.55, 0.250))))
    for k, th in ks)
# Table 5.1's three settings (I, II, III), each once for the fast method (no step)
FAST_TABLE = tuple({key: row[key] for key in ("simulation", "normal_force", "mu_s", "mu_k")}
                   for row in TABLE_5_1 if row["step"] == 0.10)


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
    step: float                            # N, k ("steps"); nan for "fast"
    period: float
    result: FrictionResult                 # a FastResult for "fast"
    wall_time: float                       # s of computer time for the run
    trace: dict = field(repr=False)        # per-tick arrays: t, f_t_desired, f_t, f_n, f_t_true, ...
    method: str = "steps"
    rate: float = math.nan                 # N/s, the fast method's ramp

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
            "method": self.method, **self._fast_summary(),
        }

    def _fast_summary(self) -> dict:
        """The fast method's extra results: mu_s_sigma, mu_k_estimate, mu_k_sigma, rate (N/s)."""
        r = self.result
        if self.method != "fast":
            return {}
        return {"mu_s_sigma": r.mu_s_sigma, "mu_k_estimate": r.mu_k, "mu_k_sigma": r.mu_k_sigma,
                "mu_k_error_percent": (r.mu_k - self.mu_k) / self.mu_k * 100.0 if self.mu_k else math.nan,
                "rate": self.rate}

    def max_inference_error(self) -> float:
        """Largest |inferred - true| force component (N) over the end-of-period measurements."""
        tr = self.trace
        idx = np.searchsorted(tr["t"], [mm.t for mm in self.result.measurements])
        idx = idx[idx < len(tr["t"])]
        if not len(idx):
            return math.nan
        return float(max(np.max(np.abs(tr["f_t"][idx] - tr["f_t_true"][idx])),
                         np.max(np.abs(tr["f_n"][idx] - tr["f_n_true"][idx]))))


def run_three_link(mu_s: float, mu_k: float, normal_force: float, step: float | None = None,
                   period: float = 1.0, hold_time: float = 0.0, timeout: float | None = None,
                   physics_rate: float = 1000.0, fine_step: float | None = None,
                   method: str = "steps", rate: float | None = None) -> ThreeLinkRun:
    """Simulate one estimation run on the wall (SI units): method "steps" (Algorithm 1, step k
    needed) or "fast" (escher_core.estimation.fast, the ramp at `rate` N/s, default
    FAST_RATE_PER_NEWTON x normal_force). Bad arguments raise ValueError naming the argument
    (mu_s > 0, 0 <= mu_k <= mu_s, normal_force > 0, step > 0, period > 0, 0 < fine_step < step:
    the coarse-to-fine second pass, escher_core.estimation.algorithm1; rate > 0)."""
    mu_s = _coefficient("mu_s", mu_s, positive=True)
    mu_k = _coefficient("mu_k", mu_k, positive=False)
    if mu_k > mu_s:
        raise ValueError(f"mu_k ({mu_k}) must not exceed mu_s ({mu_s})")
    timeout = DEFAULT_TIMEOUT if timeout is None else timeout
    if check_method(method) == "fast":
        rate = FAST_RATE_PER_NEWTON * _coefficient("normal_force", normal_force, positive=True) \
            if rate is None else rate
        est = FastEstimation(normal_force, rate, t0=PRELOAD, timeout=timeout)
    else:
        if step is None:
            raise ValueError("step (k, N) is needed by the method 'steps' (Algorithm 1)")
        est = FrictionApproximation(normal_force, step, period=period, hold_time=hold_time,
                                    timeout=timeout, t0=PRELOAD, fine_step=fine_step)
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
            if method == "fast":     # the tip's kinematic tangential speed confirms a break
                est.update(t1, f_t, f_n, slip_speed=float(WALL_TANGENT @ model.point_jacobian(
                    q1, model.tip_position(q1)) @ v1))
            else:
                est.update(t1, f_t, f_n)
            q, v = q1, v1
            # the robot's own safety stop: its tip (forward kinematics) has travelled too far
            if not est.done and np.linalg.norm(model.tip_position(q) - tip0) > MAX_EXCURSION:
                est.stop(t1, "workspace")
    trace = {k: np.asarray(val) for k, val in rec.items()}
    return ThreeLinkRun(mu_s, mu_k, float(normal_force), math.nan if step is None else float(step),
                        float(period), est.result, time.perf_counter() - wall_start, trace,
                        method, math.nan if rate is None else float(rate))


def run_table(progress=None, physics_rate: float = 1000.0, method: str = "steps",
              rate: float | None = None) -> list[tuple[dict, ThreeLinkRun]]:
    """The nine cases of Table 5.1 ("steps"), or its three settings once each ("fast": no step);
    progress(i, n, row, run) is called after each."""
    out = []
    rows = TABLE_5_1 if check_method(method) == "steps" else FAST_TABLE
    for i, row in enumerate(rows, 1):
        run = run_three_link(row["mu_s"], row["mu_k"], row["normal_force"], row.get("step"),
                             physics_rate=physics_rate, method=method, rate=rate)
        out.append((row, run))
        if progress is not None:
            progress(i, len(rows), row, run)
    return out

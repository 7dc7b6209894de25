"""One friction estimation run on ESCHER (thesis 5.4): Algorithm 1 ("steps") or the fast method
("fast", escher_core.estimation.fast) driven by the eq. 5.3 observer.

`EstimationRun.step(tick)` is called once per sensor tick, live or offline. It returns the hand
wrench setpoint to send to the controller, [0, F_T,d, F_N,d] along the chosen tangential axis of
the palm frame (thesis Algorithm 1 line 5), and the progress. After the method ends, F_T,d is
ramped back to 0 before the run reports done.

Algorithm 1 reads the mean force over average_window at its period ends; the fast method reads
every tick's force (the observer quasi-static, its own F/T low-pass) and the palm's kinematic
tangential position relative to the feet (the break: the palm leaves its place). The fast
method's noise window is the calibration (the observer's output then, before its tare); its
result's duration counts from the run's first tick (calibration included).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from escher_core.estimation import METHODS
from escher_core.estimation.algorithm1 import FrictionApproximation, FrictionResult
from escher_core.estimation.fast import FastEstimation
from escher_core.friction.filters import LowPass
from escher_core.friction.observer import HandForceObserver, ObserverConfig
from escher_core.friction.surfaces import check_surface_id
from escher_core.friction.ticks import SensorTick
from escher_core.model import names
from escher_core.model.robot_model import RobotModel

DIRECTIONS = {name: np.array(axis) for name, axis in names.TANGENTIAL_AXES.items()}   # palm frame
CANCELLED = "cancelled"     # the reason of a run ended by cancel()


@dataclass(frozen=True)
class EstimationRequest:
    """The EstimateFriction request with the estimator's defaults applied (config/
    friction_estimator.yaml: EstimatorConfig.request); validate() says what is wrong."""

    hand: str                           # a hand contact: left_hand, right_hand
    normal_force: float                 # N, F_N,d
    step: float                         # N, k
    step_period: float                  # s
    hold_time: float                    # s (thesis 5.4.3)
    max_tangential_force: float         # N
    direction: str                      # tangential axis of the palm frame: DIRECTIONS
    timeout: float                      # s of sim time
    ramp_down_time: float               # s to bring F_T back to 0
    back_off: bool = True               # hold the max's setpoint while hold_time confirms it (safer)
    average_window: float = 0.25        # s: Algorithm 1 reads the mean force over this window
    calibration_time: float = 1.0       # s at F_T,d = 0 first, to estimate the IMU bias
    start_time: float = 0.0             # s of sim time: 0 = the next tick, else the first tick at or after it
    fine_step: float = 0.0              # N: 0 = one pass (thesis); else the coarse-to-fine second pass
    method: str = "steps"               # METHODS: "steps" (Algorithm 1, thesis) or "fast"
    ramp_rate: float = 8.0              # N/s, the fast method's ramp of F_T,d
    conservative_sigmas: float = 0.0    # the controller gets mu_s - n mu_s_sigma (n >= 0)
    surface_id: str = ""                # the surface's name in the surface memory ("": none)
    fast_force_cutoff_hz: float = 0.0   # Hz, the fast method's F/T low-pass (0: the observer's own)
    confirm_sigmas: float = 2.0         # a known surface's confirmation ramps to ((1 - margin) mu_s - n sigma) F_N
    confirm_margin: float = 0.03        # fraction of the stored mu_s (the method's bias beyond its sigma)
    confirm_ramp_rate: float = 40.0     # N/s, the confirmation's ramp
    confirm_calibration_time: float = 0.2   # s, the confirmation's calibration
    confirm_hold_time: float = 0.3      # s the confirmation holds its ceiling
    contact_loss_fraction: float = 0.5  # the run aborts once the observed F_N stays below this x F_N,d ...
    contact_loss_time: float = 0.05     # ... for this long (s): the surface went from under the hand

    def validate(self) -> str:
        """'' when the request is acceptable, else what is wrong and what is accepted."""
        try:
            names.check_hand(self.hand)
        except ValueError as err:
            return str(err)
        checks = [("normal_force", self.normal_force, "> 0 N"), ("step", self.step, "> 0 N"),
                  ("step_period", self.step_period, "> 0 s"), ("max_tangential_force",
                                                               self.max_tangential_force, "> 0 N")]
        for name, value, accepted in checks:
            if not math.isfinite(value) or value <= 0:
                return f"{name} = {value} is not accepted: it must be finite and {accepted}"
        if not math.isfinite(self.calibration_time) or self.calibration_time < 0:
            return f"calibration_time = {self.calibration_time} s must be finite and >= 0"
        if not math.isfinite(self.average_window) or not 0 <= self.average_window < self.step_period:
            return f"average_window = {self.average_window} s must be in [0, step_period)"
        if not math.isfinite(self.hold_time) or self.hold_time < 0:
            return f"hold_time = {self.hold_time} is not accepted: it must be finite and >= 0 s"
        if self.step > self.max_tangential_force:
            return f"step {self.step} N exceeds max_tangential_force {self.max_tangential_force} N"
        if not math.isfinite(self.start_time) or self.start_time < 0:
            return (f"start_time = {self.start_time} s is not accepted: 0 (the next sensor tick) or the "
                    "sim time of the tick to start at (> 0)")
        if not math.isfinite(self.fine_step) or not 0 <= self.fine_step < self.step:
            return (f"fine_step = {self.fine_step} N is not accepted: 0 (one pass, the thesis's) or "
                    f"> 0 and smaller than step ({self.step} N)")
        if self.direction not in DIRECTIONS:
            return f"unknown direction '{self.direction}' (accepted: {', '.join(DIRECTIONS)})"
        if self.method not in METHODS:
            return f"unknown method '{self.method}' (accepted: {', '.join(METHODS)})"
        if self.surface_id and self.method != "fast":
            return f"surface_id {self.surface_id!r} needs method 'fast' (the surface memory keeps fast estimates)"
        if self.surface_id:
            try:
                check_surface_id(self.surface_id)
            except ValueError as err:
                return str(err)
        if not math.isfinite(self.conservative_sigmas) or self.conservative_sigmas < 0:
            return (f"conservative_sigmas = {self.conservative_sigmas} is not accepted: it must be finite "
                    "and >= 0 (the controller gets mu_s - conservative_sigmas x mu_s_sigma)")
        if self.method == "fast" and (not math.isfinite(self.ramp_rate) or self.ramp_rate <= 0):
            return f"ramp_rate = {self.ramp_rate} N/s is not accepted: it must be finite and > 0"
        return ""


@dataclass
class Progress:
    t: float
    elapsed: float
    f_t_desired: float
    f_n_desired: float
    f_t: float
    f_n: float
    mu: float
    mu_s: float
    f_t_max: float
    f_n_at_max: float
    t_max: float
    slip_detected: bool
    phase: str                       # "calibrating", "estimating", "releasing" (fine_step), "ramp_down", "done"


@dataclass
class RunOutput:
    setpoint: np.ndarray             # (3,) N, palm frame
    progress: Progress
    done: bool
    result: FrictionResult | None = None
    samples: list = field(default_factory=list)


class EstimationRun:
    """Algorithm 1 or the fast method + eq. 5.3 for one request; `t0` is the sim time of the first
    tick (s). `stored` (a fast request's surface from the surface memory, escher_core.friction.
    surfaces) makes the run a confirmation: the fast method ramps quickly to ((1 - confirm_margin) mu_s - confirm_sigmas
    sigma) F_N,d of the stored value and holds it; no slip: the result is the stored surface,
    confirmed; slip: after the ramp down a full fast estimation follows in the same run."""

    def __init__(self, model: RobotModel, request: EstimationRequest, t0: float,
                 observer_config: ObserverConfig, stored=None):
        problem = request.validate()
        if problem:
            raise ValueError(problem)
        self.request = request
        self.t0 = t0
        self.axis = DIRECTIONS[request.direction]
        observer_config = replace(observer_config, fusion_window=request.average_window)
        self.fast = request.method == "fast"
        if self.fast:       # the fast method's observer: quasi-static, its own F/T low-pass
            observer_config = replace(observer_config, quasi_static=True, force_cutoff_hz=(
                request.fast_force_cutoff_hz or observer_config.force_cutoff_hz))
        self.observer = HandForceObserver(model, request.hand, observer_config)
        self.stored = stored if self.fast else None
        self.confirming = self.stored is not None
        self.lag = LowPass.ramp_lag(observer_config.force_cutoff_hz)
        if self.fast:
            self.algorithm = self.fast_method(t0)
        else:
            self.algorithm = FrictionApproximation(
                request.normal_force, request.step, period=request.step_period, hold_time=request.hold_time,
                max_tangential_force=request.max_tangential_force, timeout=request.timeout,
                t0=t0 + request.calibration_time, back_off=request.back_off,
                fine_step=request.fine_step or None)
        self.t_calibrated = t0 + self.calibration_time
        if self.calibration_time > 0:
            self.observer.start_calibration(self.setpoint(0.0))
        self.window: deque[tuple[float, float, float]] = deque()
        self.result: FrictionResult | None = None
        self.t_end: float | None = None
        self.f_t_at_end = 0.0
        self.f_t_desired = 0.0          # N, the newest F_T,d sent
        self.cancel_requested = False

    @property
    def calibration_time(self) -> float:
        """s at F_T,d = 0 before the method (the confirmation's is shorter)."""
        return self.request.confirm_calibration_time if self.confirming else self.request.calibration_time

    def fast_method(self, t0: float) -> FastEstimation:
        """The fast method from t0: its noise window is the calibration; the tare zeroes the force;
        a confirmation ramps at confirm_ramp_rate to its ceiling."""
        r = self.request
        confirm = {}
        if self.confirming:
            ceiling = (1.0 - r.confirm_margin) * self.stored.mu_s - r.confirm_sigmas * self.stored.mu_s_sigma
            confirm = {"confirm_mu": max(1e-6, ceiling),
                       "confirm_hold": r.confirm_hold_time}
        return FastEstimation(r.normal_force, r.confirm_ramp_rate if self.confirming else r.ramp_rate, t0=t0,
                              noise_time=max(self.calibration_time, 1e-3), max_tangential_force=r.max_tangential_force,
                              timeout=r.timeout, tared=self.observer.tare.enabled, lag=self.lag, **confirm)

    def _confirmation_ended(self, t: float) -> None:
        """A confirmation's end: confirmed -> the stored surface is the result; else (slip) the
        full fast estimation follows once F_T,d is back at 0 (`_restart`)."""
        if self.result.confirmed:
            s = self.stored
            self.result = replace(self.result, mu_s=s.mu_s, mu_s_sigma=s.mu_s_sigma, mu_k=s.mu_k,
                                  mu_k_sigma=s.mu_k_sigma, duration=t - self.t0)

    def _restart(self, tick: SensorTick) -> None:
        """After a failed confirmation: a full fast estimation from this tick (its own calibration)."""
        self.confirming = False
        self.algorithm = self.fast_method(tick.t)
        self.t_calibrated = tick.t + self.calibration_time
        self.observer.start_calibration(self.setpoint(0.0))
        self.result, self.t_end = None, None

    @property
    def final(self) -> bool:
        """The run's result is its last: set, and not a failed confirmation's (after which the
        full fast estimation follows in the same run)."""
        r = self.result
        return r is not None and not (self.confirming and not r.confirmed and r.reason != CANCELLED)

    def cancel(self) -> None:
        """End Algorithm 1 on the next tick (reason "cancelled"): F_T,d then ramps from its value
        back to 0 over ramp_down_time, as after a normal end, and the run reports done."""
        self.cancel_requested = True

    def setpoint(self, f_t: float) -> np.ndarray:
        """Algorithm 1 line 5: f_e,d = [F_T,d along the axis, F_N,d along z] (palm frame, N)."""
        return f_t * self.axis + np.array([0.0, 0.0, self.request.normal_force])

    def averaged(self, t: float, f_t: float, f_n: float) -> tuple[float, float]:
        """Mean (F_T, F_N) over the last average_window s: what Algorithm 1 reads at a period end."""
        self.window.append((t, f_t, f_n))
        while self.window[0][0] < t - self.request.average_window + 1e-9:
            self.window.popleft()
        n = len(self.window)
        return sum(w[1] for w in self.window) / n, sum(w[2] for w in self.window) / n

    def slip_position(self) -> float:
        """m: the palm's position along the tangential axis relative to the stance soles (mean
        over the feet of (p_palm - p_sole) . R_palm axis; the observer has just updated the model's
        kinematics at this tick's q). A dot product of two vectors of the robot's own kinematics:
        the base estimate's pose cancels, the joint encoders alone make it."""
        m = self.observer.model
        p_palm, rotation = m.frame_placement(self.observer.palm_frame)
        axis = rotation @ self.axis
        return float(np.mean([(p_palm - m.frame_placement(names.CONTACT_FRAMES[foot])[0]) @ axis
                              for foot in names.FEET]))

    def momentum(self) -> float:
        """N s: the robot's linear momentum M v_cog along the palm's tangential axis (the model's
        CoM velocity at this tick's kinematics): what the quasi-static observer leaves out."""
        m = self.observer.model
        _, rotation = m.frame_placement(self.observer.palm_frame)
        return float(m.mass * m.vcom @ (rotation @ self.axis))

    def step(self, tick: SensorTick) -> RunOutput:
        f = self.observer(tick)
        raw_t, raw_n = float(f @ self.axis), float(f[2])
        f_t, f_n = self.averaged(tick.t, raw_t, raw_n)
        alg = self.algorithm
        if self.cancel_requested and self.result is None:
            self.result, self.t_end, self.f_t_at_end = alg.stop(tick.t, CANCELLED), tick.t, self.f_t_desired
        if self.fast and self.result is None:
            if self.observer.calibrating and tick.t >= self.t_calibrated - 1e-9:
                self.observer.finish_calibration()     # this tick's force was not tared yet: not fed
            elif alg.update(tick.t, raw_t, raw_n, slip_position=self.slip_position(), momentum=self.momentum()):
                self.result, self.t_end, self.f_t_at_end = alg.result, tick.t, alg.setpoint
                if self.confirming:
                    self._confirmation_ended(tick.t)
                elif self.stored is not None:     # the full estimate after a failed confirmation
                    self.result = replace(self.result, duration=tick.t - self.t0)
        if self.result is None and tick.t < self.t_calibrated - 1e-9:   # F_T,d = 0 while the IMU bias is estimated
            phase, f_t_d = "calibrating", 0.0
        elif self.result is None and self.confirming:
            phase, f_t_d = "confirming", alg.setpoint
        else:
            if self.observer.calibrating and self.result is None:
                self.observer.finish_calibration()
            if not self.fast and self.result is None and alg.update(tick.t, f_t, f_n):
                self.result, self.t_end, self.f_t_at_end = alg.result, tick.t, alg.setpoint
            if self.result is None:
                phase, f_t_d = ("releasing" if alg.releasing else "estimating"), alg.setpoint
            else:                                  # bring F_T back to 0
                fraction = (tick.t - self.t_end) / max(self.request.ramp_down_time, 1e-9)
                phase = "ramp_down" if fraction < 1.0 else "done"
                f_t_d = self.f_t_at_end * max(0.0, 1.0 - fraction)
                if phase == "done" and self.confirming and not self.result.confirmed \
                        and self.result.reason != CANCELLED:
                    self._restart(tick)
                    alg, phase = self.algorithm, "calibrating"
        self.f_t_desired = f_t_d
        f_t_max, f_n_at_max, t_max = ((alg.result.f_t_max, alg.result.f_n_at_max, alg.result.t_max)
                                      if alg.done else alg.running_max)
        mu_s = f_t_max / f_n_at_max if math.isfinite(f_n_at_max) and f_n_at_max > 0 else math.nan
        progress = Progress(
            t=tick.t, elapsed=tick.t - self.t0, f_t_desired=f_t_d, f_n_desired=self.request.normal_force,
            f_t=f_t, f_n=f_n, mu=f_t / f_n if f_n > 1e-6 else math.nan, mu_s=mu_s, f_t_max=f_t_max,
            f_n_at_max=f_n_at_max, t_max=t_max - self.t0 if math.isfinite(t_max) else math.nan,
            slip_detected=bool(self.result.slip_detected) if self.result else alg.slip_pending,
            phase=phase)
        if self.fast:       # what the fast method reads: this tick's force
            progress.f_t, progress.f_n = raw_t, raw_n
            progress.mu = raw_t / raw_n if raw_n > 1e-6 else math.nan
        return RunOutput(self.setpoint(f_t_d), progress, phase == "done", self.result)


def result_summary(result: FrictionResult, t0: float) -> dict:
    """The JSON-able result of a run (the keys of the live service result and `escher bag estimate`)."""
    d = asdict(result)
    d.pop("measurements", None)
    d["t_max"] = result.t_max - t0 if math.isfinite(result.t_max) else math.nan
    held = bool(getattr(result, "confirmed", False))     # a confirmation of a remembered surface
    d["success"] = bool((result.slip_detected or held) and math.isfinite(result.mu_s))
    if "mu_k" in d:        # the fast method's: the service's and the message's name
        d["mu_k_estimate"] = d.pop("mu_k")
    return d


def uncertainty(result: FrictionResult | None) -> tuple[float, float, float]:
    """(mu_s_sigma, mu_k_estimate, mu_k_sigma) of a result; nan where the method has none
    (Algorithm 1's resolution is its step k, not a sigma)."""
    if result is None or not hasattr(result, "mu_s_sigma"):
        return math.nan, math.nan, math.nan
    return float(result.mu_s_sigma), float(result.mu_k), float(result.mu_k_sigma)


def conservative_mu(result: FrictionResult, sigmas: float) -> float:
    """What the controller gets: mu_s - sigmas x mu_s_sigma (mu_s when sigma is unknown), >= 0."""
    sigma = uncertainty(result)[0]
    if sigmas <= 0 or not math.isfinite(sigma):
        return float(result.mu_s)
    return max(0.0, float(result.mu_s) - sigmas * sigma)

"""Thesis Algorithm 1, "Incremental Friction Approximation" (Section 5.2.4, eq. 5.4), as a pure,
deterministic state machine over a stream of measured samples (t, F_T, F_N).

The same class runs live (ESCHER, a ROS node feeding it the force inferred from the ankle sensors),
offline (recorded bags) and in the three-link simulation; it never sees ground truth and has no
simulator dependency.

Usage::

    est = FrictionApproximation(normal_force=5.0, step=0.1)      # F_N,d (N), k (N)
    while not est.done:
        controller.set(f_t=est.setpoint, f_n=est.normal_setpoint)  # f_e,d = [0, F_T,d, F_N,d, 0, 0, 0]
        ...one control tick...
        est.update(t, f_t_measured, f_n_measured)                 # s, N, N
    result = est.result                                           # FrictionResult

Protocol (thesis 5.3: "increased over a 1 second period and measured at the end of each period"):
- period i (i = 1, 2, ...) spans [t0 + (i-1) P, t0 + i P); its setpoint is F_T,d = i k (line 4);
- its measurement F_T,m, F_N,m is the first sample with t >= t0 + i P; the setpoint then steps up;
- a measurement above the running maximum F_T,max becomes the new maximum; one that does not rise
  above it (F_T,m <= F_T,max, the loop condition of line 11) is the drop that signals slip: static
  friction has given way to the lower kinetic friction;
- with hold_time = 0 the run ends at the first drop; with hold_time > 0 (ESCHER, thesis 5.4.3: 3.5 s)
  the maximum must stay the highest for hold_time after it was measured ("measurement continues for
  3.5 seconds after the approximated maximum value"): the increments go on, and a later measurement
  above the maximum (the drop was noise, the contact still sticks) replaces it;
- mu_s = F_T,max / F_N,m at the maximum (eq. 5.4);
- other ends: the next setpoint would exceed max_tangential_force ("max_tangential_force"), t - t0
  reaches timeout ("timeout"), or a measured F_N <= 0 ("lost_contact"); then, unless a drop had been
  measured (slip_detected), mu_s (if any maximum was measured) is only a lower bound.

Beyond the thesis, `fine_step` (coarse to fine; the thesis trades accuracy for time through k alone,
5.3: "small k values have a longer execution time"): once the coarse pass's maximum is confirmed,
F_T,d goes to 0 for one period, so that a sliding contact stops and sticks again, and a second pass
starts at the coarse maximum F_T,max (the measured force, which the contact held) plus fine_step
and rises by fine_step; its measurements are compared with the coarse maximum, so the first fine
reading that does not rise above the highest one so far is the drop. mu_s then has the resolution
of fine_step, after far fewer periods than a single pass at k = fine_step; and where the coarse
maximum was a kinetic reading (mu_k F_N above the last multiple of k that stuck, Table 5.1 III),
the fine pass starts below the static limit and finds it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from escher_core.estimation.outcome import EstimationOutcome, number as _number

# sample times within this of a period end count as the end (float sums of the tick length)
TIME_EPS = 1e-6  # s


@dataclass(frozen=True)
class Measurement:
    """One end-of-period measurement: time (s), setpoint F_T,d (N), measured F_T and F_N (N)."""
    t: float
    f_t_desired: float
    f_t: float
    f_n: float


@dataclass(frozen=True)
class FrictionResult:
    mu_s: float              # eq. 5.4: F_T,max / F_N at the max (nan if no maximum was measured)
    f_t_max: float           # N
    f_n_at_max: float        # N
    t_max: float             # s, time of the maximum (nan if none)
    duration: float          # s, from t0 to the end of the run
    slip_detected: bool
    reason: str              # "slip", "max_tangential_force", "timeout", "lost_contact", or stop()'s
    measurements: tuple[Measurement, ...]

    def as_dict(self) -> dict:
        return {"mu_s": self.mu_s, "f_t_max": self.f_t_max, "f_n_at_max": self.f_n_at_max,
                "t_max": self.t_max, "duration_s": self.duration,
                "slip_detected": self.slip_detected, "reason": self.reason,
                "measurements": [[m.t, m.f_t_desired, m.f_t, m.f_n] for m in self.measurements]}


class FrictionApproximation(EstimationOutcome):
    """Algorithm 1 of the thesis. Parameters (SI): normal_force F_N,d > 0 (N), step k > 0 (N),
    period > 0 (s, default 1), hold_time >= 0 (s, default 0), max_tangential_force > 0 (N, optional),
    timeout > 0 (s, optional), t0 (s, start time of period 1), back_off (default False: the
    thesis's rule, the increments go on while hold_time runs; True: after a drop the setpoint goes
    back to the one at which the maximum was measured, so a robot's hand is not driven further into
    sliding while the maximum is confirmed: it holds the tangential force measured at the drop,
    about the kinetic friction force, so a sliding contact is not accelerated further), fine_step
    (optional, 0 < fine_step < step, N: the coarse-to-fine second pass of the module docstring).
    Bad values raise ValueError naming the argument."""

    NAME = "Algorithm 1"

    def __init__(self, normal_force: float, step: float, period: float = 1.0,
                 hold_time: float = 0.0, max_tangential_force: float | None = None,
                 timeout: float | None = None, t0: float = 0.0, back_off: bool = False,
                 fine_step: float | None = None) -> None:
        self.normal_force = _number("normal_force", normal_force, positive=True)
        self.step = _number("step", step, positive=True)
        self.period = _number("period", period, positive=True)
        self.hold_time = _number("hold_time", hold_time, nonneg=True)
        self.max_tangential_force = _number("max_tangential_force", max_tangential_force,
                                            positive=True, optional=True)
        self.timeout = _number("timeout", timeout, positive=True, optional=True)
        self.t0 = _number("t0", t0)
        if self.max_tangential_force is not None and self.step > self.max_tangential_force:
            raise ValueError(f"step ({self.step}) must not exceed max_tangential_force "
                             f"({self.max_tangential_force})")
        self.back_off = bool(back_off)
        self.fine_step = _number("fine_step", fine_step, positive=True, optional=True)
        if self.fine_step is not None and self.fine_step >= self.step:
            raise ValueError(f"fine_step ({self.fine_step}) must be smaller than step ({self.step})")
        self._increments = 1          # F_T,d = base + increments * k
        self._base = 0.0              # N, the pass's starting setpoint (the fine pass: F_T,max)
        self._k = self.step           # N, the pass's increment
        self._fine = False            # the fine pass (or the release before it) has begun
        self._releasing = False       # F_T,d = 0 until the fine pass starts at _pass_t0
        self._pass_t0 = self.t0       # s, start of the pass's period 1
        self._hold_setpoint: float | None = None   # back_off: F_T,d held after a drop (N)
        self._period_index = 1        # the period whose end is awaited
        self._f_t_max = 0.0           # line 2: F_T,max = 0
        self._f_n_at_max = math.nan
        self._t_max = math.nan
        self._slip_pending = False    # a drop was measured; waiting out hold_time
        self._t_last = -math.inf
        self._measurements: list[Measurement] = []
        self._result: FrictionResult | None = None

    # --- what the caller drives the force controller with
    @property
    def setpoint(self) -> float:
        """F_T,d (N): the tangential force to apply now."""
        if self._hold_setpoint is not None:
            return self._hold_setpoint
        return self._nominal_setpoint

    @property
    def _nominal_setpoint(self) -> float:
        """line 4 (the pass's staircase): base + increments * k (N)."""
        return self._base + self._increments * self._k

    @property
    def releasing(self) -> bool:
        """F_T,d is 0 between the coarse and the fine pass (fine_step)."""
        return self._releasing

    @property
    def running_max(self) -> tuple[float, float, float]:
        """(F_T,max N, F_N at the max N, time of the max s; nan before the first maximum) so far."""
        return self._f_t_max, self._f_n_at_max, self._t_max

    @property
    def slip_pending(self) -> bool:
        """A drop has been measured and hold_time is running."""
        return self._slip_pending

    @property
    def normal_setpoint(self) -> float:
        """F_N,d (N): the normal force to hold."""
        return self.normal_force

    # --- the state machine
    def update(self, t: float, f_t: float, f_n: float) -> bool:
        """Feed one sample: time t (s), measured tangential F_T and normal F_N force (N) at the
        contact. Returns True once the run is over (then `result` holds the estimate)."""
        t = _number("t", t)
        f_t = _number("f_t", f_t)
        f_n = _number("f_n", f_n)
        if self._result is not None:
            return True
        if t < self._t_last:
            raise ValueError(f"t must not decrease: got {t} after {self._t_last}")
        self._t_last = t
        if t < self.t0 - TIME_EPS:
            return False
        if self._releasing and t >= self._pass_t0 - TIME_EPS:
            self._releasing, self._hold_setpoint = False, None      # the fine pass begins
        if not self._releasing and t >= self._pass_t0 + self._period_index * self.period - TIME_EPS:
            self._measure(t, f_t, f_n)
        if self._result is None and self._slip_pending and \
                t - self._t_max >= self.hold_time - TIME_EPS:
            if self._fine_pass_fits():
                self._start_release(t)
            else:
                self._finish(t, "slip")
        if self._result is None and self.timeout is not None and \
                t - self.t0 >= self.timeout - TIME_EPS:
            self._finish(t, "timeout")
        return self._result is not None

    def _fine_pass_fits(self) -> bool:
        """A fine pass is asked for, not run yet, and its first setpoint is within max_tangential_force."""
        if self.fine_step is None or self._fine:
            return False
        first = max(0.0, self._f_t_max) + self.fine_step
        return self.max_tangential_force is None or first <= self.max_tangential_force * (1.0 + 1e-12)

    def _start_release(self, t: float) -> None:
        """The coarse maximum is confirmed: F_T,d = 0 for one period, then the fine pass."""
        self._fine, self._releasing, self._slip_pending = True, True, False
        self._hold_setpoint = 0.0
        self._pass_t0, self._period_index = t + self.period, 1
        self._base, self._k, self._increments = max(0.0, self._f_t_max), self.fine_step, 1

    def _measure(self, t: float, f_t: float, f_n: float) -> None:
        self._measurements.append(Measurement(t, self.setpoint, f_t, f_n))
        self._period_index += 1
        if f_n <= 0.0:
            self._finish(t, "lost_contact")
            return
        if f_t > self._f_t_max:                 # line 11: still rising -> new maximum
            self._f_t_max, self._f_n_at_max, self._t_max = f_t, f_n, t
            self._hold_setpoint = None
            self._slip_pending = False
        else:                                   # the drop: F_T,m <= F_T,max
            if not self._slip_pending and not math.isfinite(self._t_max):
                # no tangential force was ever held: F_T,max stays 0 (line 2), mu_s ~ 0
                self._f_t_max, self._f_n_at_max, self._t_max = 0.0, f_n, self.t0
            self._slip_pending = True
        if self._slip_pending and t - self._t_max >= self.hold_time - TIME_EPS:
            return                              # update() ends the run ("slip") or the pass
        if self._slip_pending and self.back_off:   # confirm the max without pushing on
            self._hold_setpoint = max(0.0, min(f_t, self._nominal_setpoint))
            return
        nxt = self._base + (self._increments + 1) * self._k   # line 4: F_T,d += k
        if self.max_tangential_force is not None and \
                nxt > self.max_tangential_force * (1.0 + 1e-12):
            if not self._slip_pending:          # a drop seen: hold F_T,d while hold_time runs
                self._finish(t, "max_tangential_force")
            return
        self._increments += 1

    def _finish(self, t: float, reason: str) -> None:
        has_max = math.isfinite(self._t_max)
        self._result = FrictionResult(
            mu_s=self._f_t_max / self._f_n_at_max if has_max else math.nan,   # eq. 5.4
            f_t_max=self._f_t_max if has_max else math.nan,
            f_n_at_max=self._f_n_at_max, t_max=self._t_max, duration=t - self.t0,
            slip_detected=reason == "slip" or self._slip_pending, reason=reason,
            measurements=tuple(self._measurements))


def run_on_samples(samples, **params) -> FrictionResult:
    """Offline: run Algorithm 1 over an iterable of (t, F_T, F_N) samples (e.g. from a bag).
    The setpoints are not applied to anything; the samples must already contain the experiment."""
    est = FrictionApproximation(**params)
    for t, f_t, f_n in samples:
        if est.update(t, f_t, f_n):
            return est.result
    raise ValueError("the samples ended before Algorithm 1 finished "
                     f"({len(est.measurements)} periods measured)")

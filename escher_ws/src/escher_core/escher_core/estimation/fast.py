"""The fast method (issue 16, beyond the thesis: chapter 6 names faster estimation as future work):
a continuous ramp of the tangential setpoint with the break found in the per-tick force signal.

Same tick interface as Algorithm 1 (`escher_core.estimation.algorithm1.FrictionApproximation`):
`setpoint`, `normal_setpoint`, `update(t, f_t, f_n, slip_speed=None)`, `done`, `result`, `stop`,
`running_max`, `slip_pending`, `releasing`, `measurements`; it reads every sample (no period
average: the caller feeds the raw observer output at its tick rate).

Protocol (times from t0, SI units):
- noise window [t0, t0 + noise_time): F_T,d = 0; the samples give the observer's noise
  (standard deviation of F_T and F_N, their lag-1 autocorrelation) and the zero of F_T;
- ramp: F_T,d = start_force + rate (t - t_ramp), continuous, so the break is off any step grid;
- the break: the smoothed F_T (mean over `smoothing` s) falls below its running maximum by more
  than max(drop_sigmas x its noise, min_drop_fraction x the maximum), and, when the caller gives
  the hand's kinematic tangential speed, that speed exceeds slip_speed (the hand moves: the drop is
  slip, not noise);
- F_T at the break: a straight line fitted to the raw F_T over the `fit_window` s before the
  break (the ramp), evaluated at the break (`_set_break`: free of the smoothing's lag and of a
  noise spike a plain maximum would pick); F_N is the mean over the same samples; eq. 5.4:
  mu_s = F_T / F_N at the break;
- kinetic phase: F_T,d is held at the smoothed F_T at detection (about the kinetic friction force,
  so the sliding hand is not accelerated further); after kinetic_settle s, mu_k = mean F_T / F_N
  over kinetic_window s, mu_k_sigma its standard error (the samples' autocorrelation counted).

mu_s_sigma propagates to the ratio the fit's standard error (the calibration noise, n samples
counted as n (1 - r) / (1 + r) independent ones for a lag-1 autocorrelation r), the standard error
of the zero taken out, and the ramp's resolution (rate x one sample period, uniform: / sqrt(12)).

Confirmation (surface memory): given `confirm_mu`, the ramp stops at confirm_mu x F_N,d and the
setpoint is held for confirm_hold s. No break: the result is "confirmed" (the contact held the
stored value; mu_s is then the stored value, sigma the stored sigma, set by the caller). A break
during the ramp or the hold is a full estimate of the fast method (the ramp from 0 to the break).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from escher_core.estimation.algorithm1 import TIME_EPS, FrictionResult, Measurement
from escher_core.estimation.outcome import EstimationOutcome, number as _number

METHOD = "fast"


@dataclass(frozen=True)
class FastResult(FrictionResult):
    """FrictionResult plus the fast method's uncertainty and kinetic coefficient."""

    mu_s_sigma: float = math.nan     # standard deviation of mu_s (1)
    mu_k: float = math.nan           # mean F_T / F_N while sliding (nan if not measured)
    mu_k_sigma: float = math.nan     # standard error of mu_k
    confirmed: bool = False          # a confirmation run held confirm_mu without slip
    method: str = METHOD

    def as_dict(self) -> dict:
        return {**super().as_dict(), "mu_s_sigma": self.mu_s_sigma, "mu_k": self.mu_k,
                "mu_k_sigma": self.mu_k_sigma, "confirmed": self.confirmed, "method": self.method}


def effective_samples(x: np.ndarray) -> float:
    """n (1 - r) / (1 + r), r the lag-1 autocorrelation of x (clipped to [0, 0.999]): how many
    independent samples a correlated (low-passed) series is worth for its mean."""
    n = len(x)
    if n < 3:
        return float(max(n, 1))
    d = x - x.mean()
    var = float(d @ d)
    r = float(d[1:] @ d[:-1]) / var if var > 0 else 0.0
    r = min(max(r, 0.0), 0.999)
    return max(1.0, n * (1.0 - r) / (1.0 + r))


def ratio_sigma(num: float, num_sigma: float, den: float, den_sigma: float) -> float:
    """First-order propagation to num / den of independent errors: sigma of a ratio (1)."""
    ratio = num / den
    return abs(ratio) * math.hypot(num_sigma / num if num else 0.0, den_sigma / den)


class FastEstimation(EstimationOutcome):
    """A ramp of F_T,d and the break in the per-tick signal (module docstring). Parameters (SI):
    normal_force F_N,d > 0 (N), rate > 0 (N/s), t0 (s), noise_time > 0 (s), start_force >= 0 (N),
    smoothing > 0 (s), fit_window > 0 (s), drop_sigmas > 0, min_drop_fraction in (0, 1),
    slip_speed > 0 (m/s, used when update() is given a speed), kinetic_settle >= 0 (s),
    kinetic_window > 0 (s), max_tangential_force > 0 (N, optional), timeout > 0 (s, optional),
    confirm_mu > 0 (optional) and confirm_hold > 0 (s), tared (the caller zeroes F_T over the noise
    window itself, e.g. the observer's tare: no zero is taken out, its error is still counted). Bad values raise ValueError naming them."""

    NAME = "the fast estimation"

    def __init__(self, normal_force: float, rate: float, t0: float = 0.0, noise_time: float = 0.5,
                 start_force: float = 0.0, smoothing: float = 0.02, fit_window: float = 0.1,
                 drop_sigmas: float = 5.0, min_drop_fraction: float = 0.03,
                 slip_speed: float = 0.002, kinetic_settle: float = 0.05,
                 kinetic_window: float = 0.3, max_tangential_force: float | None = None,
                 timeout: float | None = None, confirm_mu: float | None = None,
                 confirm_hold: float = 0.3, tared: bool = False, lag: float = 0.0,
                 slip_distance: float = 5e-5, stick_distance: float = 1e-6,
                 fit_settle: float = 0.1, restick_samples: int = 5) -> None:
        self.normal_force = _number("normal_force", normal_force, positive=True)
        self.rate = _number("rate", rate, positive=True)
        self.t0 = _number("t0", t0)
        self.noise_time = _number("noise_time", noise_time, positive=True)
        self.start_force = _number("start_force", start_force, nonneg=True)
        self.smoothing = _number("smoothing", smoothing, positive=True)
        self.fit_window = _number("fit_window", fit_window, positive=True)
        self.drop_sigmas = _number("drop_sigmas", drop_sigmas, positive=True)
        self.min_drop_fraction = _number("min_drop_fraction", min_drop_fraction, positive=True)
        if self.min_drop_fraction >= 1.0:
            raise ValueError(f"min_drop_fraction must be in (0, 1), got {min_drop_fraction!r}")
        self.slip_speed = _number("slip_speed", slip_speed, positive=True)
        self.kinetic_settle = _number("kinetic_settle", kinetic_settle, nonneg=True)
        self.kinetic_window = _number("kinetic_window", kinetic_window, positive=True)
        self.max_tangential_force = _number("max_tangential_force", max_tangential_force,
                                            positive=True, optional=True)
        self.timeout = _number("timeout", timeout, positive=True, optional=True)
        self.confirm_mu = _number("confirm_mu", confirm_mu, positive=True, optional=True)
        self.confirm_hold = _number("confirm_hold", confirm_hold, positive=True)
        self.tared = bool(tared)    # the caller's force is already zeroed over the noise window
        self.lag = _number("lag", lag, nonneg=True)
        self.slip_distance = _number("slip_distance", slip_distance, positive=True)
        self.stick_distance = _number("stick_distance", stick_distance, positive=True)
        if self.stick_distance >= self.slip_distance:
            raise ValueError(f"stick_distance ({stick_distance}) must be smaller than slip_distance ({slip_distance})")
        self.fit_settle = _number("fit_settle", fit_settle, nonneg=True)
        if isinstance(restick_samples, bool) or not isinstance(restick_samples, int) or restick_samples < 1:
            raise ValueError(f"restick_samples must be an integer >= 1, got {restick_samples!r}")
        self.restick_samples = restick_samples
        self._returning: list[tuple[float, float, float]] = []   # in-band samples after an excursion
        self._away = False                                    # the palm is out of the stick band
        self._ramp: list[tuple[float, float, float]] = []     # (t, F_T, F_N) of the ramp (position mode)
        self._position_ref: float | None = None               # m, the contact's position at the ramp start
        self._t_still = math.nan                              # s, newest sample within stick_distance
        self.t_ramp = self.t0 + self.noise_time
        self._noise: list[tuple[float, float]] = []
        self._ft_zero = self._zero_sigma = 0.0
        self._sd_smooth = math.nan          # N, std of the smoothed F_T in the noise window
        self._noise_ft = self._noise_fn = 0.0
        self._n_eff_ratio = 1.0             # effective / actual samples of the raw signal
        self._dt = math.nan                 # s, the sample period seen
        self._smooth: deque[tuple[float, float, float]] = deque()
        self._raw: deque[tuple[float, float, float]] = deque()    # (t, F_T, F_N), fit_window + smoothing
        self._max = (-math.inf, math.nan, math.nan)               # smoothed F_T max, F_N there, t
        self._max_fit: list[tuple[float, float, float]] = []      # raw samples up to the max
        self._break: tuple[float, float, float, float] | None = None   # t, F_T, F_N, sigma_mu
        self._hold: float | None = None     # N, F_T,d held after the break / at the ceiling
        self._t_ceiling: float | None = None
        self._held: list[tuple[float, float]] = []      # (F_T, F_N) while a confirmation holds
        self._kinetic: list[float] = []
        self._drop_pending = False
        self._t_last = -math.inf
        self._measurements: list[Measurement] = []
        self._result: FastResult | None = None

    # --- what the caller drives the force controller with
    @property
    def setpoint(self) -> float:
        """F_T,d (N): 0 in the noise window, then the ramp; held after the break (or the ceiling)."""
        if self._hold is not None:
            return self._hold
        if self._t_last < self.t_ramp - TIME_EPS:
            return 0.0
        return self.start_force + self.rate * max(0.0, self._t_last - self.t_ramp)

    @property
    def normal_setpoint(self) -> float:
        return self.normal_force

    @property
    def ceiling(self) -> float | None:
        """N, F_T,d where a confirmation ramp stops (None: a full estimate)."""
        return None if self.confirm_mu is None else self.confirm_mu * self.normal_force

    @property
    def releasing(self) -> bool:
        return False

    @property
    def phase(self) -> str:
        """"noise", "ramp", "hold" (confirmation ceiling), "kinetic" (after the break)."""
        if self._break is not None:
            return "kinetic"
        if self._t_ceiling is not None:
            return "hold"
        return "noise" if self._t_last < self.t_ramp - TIME_EPS else "ramp"

    @property
    def running_max(self) -> tuple[float, float, float]:
        if self._break is not None:
            return self._break[1], self._break[2], self._break[0]
        f, fn, t = self._max
        return (f, fn, t) if math.isfinite(f) else (0.0, math.nan, math.nan)

    @property
    def slip_pending(self) -> bool:
        return self._break is not None

    # --- the state machine
    def update(self, t: float, f_t: float, f_n: float, slip_speed: float | None = None,
               slip_position: float | None = None, momentum: float | None = None) -> bool:
        """Feed one sample: t (s), measured F_T and F_N (N), optionally the hand's kinematic
        tangential speed (m/s) or its tangential position relative to the stance (m: the position
        mode, `_position_sample`), and the linear momentum along the tangential axis (N s, M v_cog:
        the kinetic phase's mean force is the caller's quasi-static force plus its change over the
        window, eq. 5.3's M xdd_cog term in the mean). Returns True once the run is over."""
        t, f_t, f_n = _number("t", t), _number("f_t", f_t), _number("f_n", f_n)
        speed = None if slip_speed is None else abs(_number("slip_speed", slip_speed))
        position = _number("slip_position", slip_position, optional=True)
        if self._result is not None:
            return True
        if t < self._t_last:
            raise ValueError(f"t must not decrease: got {t} after {self._t_last}")
        if math.isfinite(self._t_last) and t > self._t_last:
            self._dt = t - self._t_last if not math.isfinite(self._dt) else min(self._dt, t - self._t_last)
        self._t_last = t
        if t < self.t0 - TIME_EPS:
            return False
        if f_n <= 0.0:
            self._finish(t, "lost_contact")
            return True
        if t < self.t_ramp - TIME_EPS:
            self._noise.append((f_t, f_n))
            return False
        if self._noise and not math.isfinite(self._sd_smooth):
            self._fix_noise()
        f_t -= self._ft_zero
        if self._break is not None:
            self._kinetic_sample(t, f_t, f_n, _number("momentum", momentum, optional=True))
        elif position is not None:
            self._position_sample(t, f_t, f_n, position)
        else:
            self._ramp_sample(t, f_t, f_n, speed)
        if self._result is None and self.timeout is not None and t - self.t0 >= self.timeout - TIME_EPS:
            self._finish(t, "timeout")
        return self._result is not None

    def _fix_noise(self) -> None:
        """The noise window's statistics: zero of F_T, std of F_T and F_N, of the smoothed F_T."""
        ft = np.array([s[0] for s in self._noise])
        fn = np.array([s[1] for s in self._noise])
        self._ft_zero = 0.0 if self.tared else float(ft.mean())
        self._noise_ft, self._noise_fn = float(ft.std()), float(fn.std())
        n_eff = effective_samples(ft)
        self._n_eff_ratio = n_eff / len(ft)
        self._zero_sigma = self._noise_ft / math.sqrt(n_eff)      # N, of the zero taken out
        width = max(1, int(round(self.smoothing / self._dt))) if math.isfinite(self._dt) else 1
        smoothed = np.convolve(ft, np.ones(width) / width, mode="valid") if len(ft) >= width else ft
        self._sd_smooth = float(smoothed.std()) if len(smoothed) > 1 else self._noise_ft

    def _ramp_sample(self, t: float, f_t: float, f_n: float, speed: float | None) -> None:
        self._raw.append((t, f_t, f_n))
        while self._raw[0][0] < t - self.fit_window - self.smoothing - TIME_EPS:
            self._raw.popleft()
        self._smooth.append((t, f_t, f_n))
        while self._smooth[0][0] <= t - self.smoothing + TIME_EPS:
            self._smooth.popleft()
        n = len(self._smooth)
        ft_s = sum(s[1] for s in self._smooth) / n
        fn_s = sum(s[2] for s in self._smooth) / n
        if ft_s > self._max[0]:
            self._max = (ft_s, fn_s, t)
            self._max_fit = list(self._raw)
            self._drop_pending = False
        threshold = max(self.drop_sigmas * (self._sd_smooth if math.isfinite(self._sd_smooth) else 0.0),
                        self.min_drop_fraction * max(self._max[0], 0.0))
        dropped = self._max[0] > 0 and ft_s < self._max[0] - threshold
        moving = speed is None or speed > self.slip_speed
        if dropped and moving:
            self._measurements.append(Measurement(t, self.setpoint, f_t, f_n))
            self._set_break(t, ft_s)
            return
        self._drop_pending = dropped
        self._check_limits(t, f_t, f_n)

    def _position_sample(self, t: float, f_t: float, f_n: float, position: float) -> None:
        """The position mode: the contact point's kinematic position (joint encoders, relative to
        the stance feet) stays put to micrometres while the contact sticks. Slip: it has moved more
        than slip_distance from where the ramp began; the break is the newest earlier sample still
        within stick_distance. F_T there: a line fitted to the ramp's F_T from fit_settle after its
        start up to the break, evaluated at the break and advanced by slope x lag (the caller's
        filter lag on a ramp); F_N: the mean over the same samples (eq. 5.4)."""
        if self._position_ref is None:
            self._position_ref = position
        moved = abs(position - self._position_ref)
        if moved <= self.stick_distance:
            self._still_sample(t, f_t, f_n)
        else:
            self._away, self._returning = True, []
            if moved > self.slip_distance:
                self._measurements.append(Measurement(t, self.setpoint, f_t, f_n))
                self._set_break_from_ramp(t)
                return
        self._check_limits(t, f_t, f_n)

    def _still_sample(self, t: float, f_t: float, f_n: float) -> None:
        """A sample within stick_distance. After an excursion out of the band the palm counts as
        still again only after restick_samples such samples in a row: a palm moving back through
        its place on its way to slipping (ESCHER's palm first yields a few micrometres against the
        push, then slides with it) is not a still sample, so the break stays where it first left."""
        if self._away:
            self._returning.append((t, f_t, f_n))
            if len(self._returning) < self.restick_samples:
                return
            samples, self._returning, self._away = self._returning, [], False
        else:
            samples = [(t, f_t, f_n)]
        self._ramp.extend(samples)
        self._t_still = samples[-1][0]

    def _set_break_from_ramp(self, t_detect: float) -> None:
        s = np.array(self._ramp) if self._ramp else np.zeros((0, 3))
        t_b = self._t_still if math.isfinite(self._t_still) else t_detect
        fit = s[s[:, 0] >= self.t_ramp + self.fit_settle - TIME_EPS] if len(s) else s
        if len(fit) < 10:
            fit = s
        dt = self._dt if math.isfinite(self._dt) else 0.0
        if len(fit) >= 3 and np.ptp(fit[:, 0]) > 0:
            ts = fit[:, 0] - t_b
            slope, offset = np.polyfit(ts, fit[:, 1], 1)
            residual = fit[:, 1] - (slope * ts + offset)
            n_eff = max(2.0, effective_samples(residual))
            width = float(np.ptp(ts))
            d = -float(ts.max())                  # from the last fitted sample to the break (>= 0)
            # a least-squares line's value at distance d past the end of a window W:
            # sigma^2 (1/n + (W/2 + d)^2 / (n W^2 / 12)), n the effective samples
            fit_sigma = float(residual.std()) * math.sqrt((1.0 + 12.0 * (width / 2 + d) ** 2 / width ** 2) / n_eff)
            f_break = float(offset + slope * self.lag)
            f_n = float(fit[:, 2].mean())
            fn_sigma = float(fit[:, 2].std()) / math.sqrt(max(1.0, effective_samples(fit[:, 2])))
        elif len(fit):
            slope, f_break, fit_sigma = self.rate, float(fit[-1, 1]), self._noise_ft
            f_n, fn_sigma = float(fit[-1, 2]), self._noise_fn
        else:
            self._finish(t_detect, "slip_at_start")
            return
        # the break lies between the last still sample and the next one: uniform over a tick
        resolution = abs(slope) * dt / math.sqrt(12.0)
        f_sigma = math.sqrt(fit_sigma ** 2 + resolution ** 2 + self._zero_sigma ** 2)
        self._break = (t_b, f_break, f_n, ratio_sigma(f_break, f_sigma, f_n, fn_sigma))
        self._t_detect = t_detect
        self._hold = max(0.0, min(self.setpoint, f_break))

    def _check_limits(self, t: float, f_t: float, f_n: float) -> None:
        """The confirmation's ceiling and hold (its samples: what the contact held), max_tangential_force."""
        ceiling = self.ceiling
        if ceiling is not None and self._t_ceiling is None and self.setpoint >= ceiling:
            self._t_ceiling, self._hold = t, ceiling
        if self._t_ceiling is not None:
            self._held.append((f_t, f_n))
        if self._t_ceiling is not None and t - self._t_ceiling >= self.confirm_hold - TIME_EPS:
            self._finish(t, "confirmed")
            return
        if self.max_tangential_force is not None and self.setpoint > self.max_tangential_force:
            self._finish(t, "max_tangential_force")

    def _set_break(self, t_detect: float, ft_smoothed: float) -> None:
        """The break (eq. 5.4 there): the smoothed maximum lies after the break, by less than the
        smoothing window (a moving mean peaks where its newest sample has fallen to its oldest),
        so the raw F_T up to `smoothing` before it is the ramp: a line is fitted to it, and the
        break is the newest later sample still on that line (within 2 residual deviations); F_T
        at the break is the line's value there."""
        _, _, t_max = self._max
        s = np.array(self._max_fit)
        rel = s[:, 0] - t_max
        ramp = rel <= -self.smoothing + TIME_EPS
        ts, ft, fn = rel[ramp], s[ramp, 1], s[ramp, 2]
        if len(ts) >= 3 and np.ptp(ts) > 0:
            slope, offset = np.polyfit(ts, ft, 1)
            # the residual's deviation; a floor for a noise-free signal's rounding (1e-9 N)
            spread = max(float(np.std(ft - (slope * ts + offset))), 1e-9)
            late = ~ramp
            on_line = late & (s[:, 1] >= slope * rel + offset - 2.0 * spread)
            t_b = float(rel[on_line].max()) if on_line.any() else float(ts.max())
            f_break = float(slope * t_b + offset)
            n_eff = max(2.0, len(ts) * self._n_eff_ratio)
            # standard error of a least-squares line's value at distance d past the end of a
            # window W: sigma sqrt(1/n + (W/2 + d)^2 / (n W^2 / 12)), n the effective samples
            width = float(np.ptp(ts))
            d = t_b - float(ts.max())
            fit_sigma = self._noise_ft * math.sqrt((1.0 + 12.0 * (width / 2 + d) ** 2 / width ** 2) / n_eff)
        else:
            t_b, f_break, fit_sigma = float(rel[-1]), float(s[:, 1].max()), self._noise_ft
        dt = self._dt if math.isfinite(self._dt) else 0.0
        resolution = self.rate * dt / math.sqrt(12.0)
        f_n = float(np.mean(s[:, 2]))
        fn_sigma = self._noise_fn / math.sqrt(max(1.0, len(s) * self._n_eff_ratio))
        f_sigma = math.sqrt(fit_sigma ** 2 + resolution ** 2 + self._zero_sigma ** 2)
        sigma = ratio_sigma(f_break, f_sigma, f_n, fn_sigma)
        self._break = (t_max + t_b, f_break, f_n, sigma)
        self._t_detect = t_detect
        self._hold = max(0.0, min(ft_smoothed, self.setpoint))

    def _kinetic_sample(self, t: float, f_t: float, f_n: float, momentum: float | None) -> None:
        start = self._t_detect + self.kinetic_settle
        if t >= start - TIME_EPS:
            self._kinetic.append((t, f_t, f_n, math.nan if momentum is None else momentum))
        if t >= start + self.kinetic_window - TIME_EPS:
            self._finish(t, "slip")

    def _mu_k(self) -> tuple[float, float]:
        """mu_k = (mean F_T + dP/T) / mean F_N over the kinetic window (dP: the momentum's change,
        its first and last tenth averaged; 0 when not given), and its standard error."""
        k = np.array(self._kinetic)
        t, f_t, f_n, p = k.T
        correction = 0.0
        if len(k) >= 10 and np.all(np.isfinite(p)) and np.ptp(t) > 0:
            tenth = max(1, len(k) // 10)
            correction = (p[-tenth:].mean() - p[:tenth].mean()) / (t[-tenth:].mean() - t[:tenth].mean())
        mu_k = float((f_t.mean() + correction) / f_n.mean())
        ratio = f_t / f_n
        sigma = float(ratio.std() / math.sqrt(effective_samples(ratio))) if len(k) > 1 else math.nan
        return mu_k, sigma

    def _finish(self, t: float, reason: str) -> None:
        mu_k = mu_k_sigma = math.nan
        if self._kinetic:
            mu_k, mu_k_sigma = self._mu_k()
        if self._break is not None:
            t_b, f_b, fn_b, sigma = self._break
            mu_s = f_b / fn_b                                     # eq. 5.4 at the break
        elif self._held:                  # a confirmation: the mean force the contact held
            f_b, fn_b = (float(x) for x in np.mean(self._held, axis=0))
            mu_s, sigma, t_b = f_b / fn_b, math.nan, self._t_ceiling
        else:
            f, fn, t_b = self._max
            f_b, fn_b = (f, fn) if math.isfinite(f) else (math.nan, math.nan)
            mu_s = f_b / fn_b if math.isfinite(f_b) else math.nan  # a lower bound only
            sigma = math.nan
        self._result = FastResult(
            mu_s=mu_s, f_t_max=f_b, f_n_at_max=fn_b, t_max=t_b, duration=t - self.t0,
            slip_detected=self._break is not None, reason=reason,
            measurements=tuple(self._measurements), mu_s_sigma=sigma, mu_k=mu_k,
            mu_k_sigma=mu_k_sigma, confirmed=reason == "confirmed")

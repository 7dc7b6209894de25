"""Thesis Algorithm 1 (escher_core.estimation.algorithm1) on synthetic sample streams whose answer is
worked out by hand in each test (no simulator)."""
import math

import numpy as np
import pytest

from escher_core.estimation.algorithm1 import FrictionApproximation, run_on_samples

RATE = 1000.0  # Hz, sample rate of the synthetic streams


class CoulombPlant:
    """Ideal stick-slip contact: F_T = F_T,d while F_T,d <= mu_s F_N; after that it slides for good
    at F_T = mu_k F_N. `dips` maps a period end time (s) to a reading that replaces the true one."""

    def __init__(self, mu_s, mu_k, f_n, dips=None):
        self.mu_s, self.mu_k, self.f_n, self.slid = mu_s, mu_k, f_n, False
        self.dips = dips or {}

    def __call__(self, t, f_t_desired):
        if f_t_desired > self.mu_s * self.f_n:
            self.slid = True
        f_t = self.mu_k * self.f_n if self.slid else f_t_desired
        for t_dip, value in self.dips.items():
            if abs(t - t_dip) < 0.5 / RATE:
                f_t = value
        return f_t, self.f_n


def run_closed_loop(est, plant, t_end=200.0):
    n = 0
    setpoints = []
    while not est.done:
        f_t_d = est.setpoint          # applied during the next tick
        setpoints.append(f_t_d)
        n += 1
        t = n / RATE
        assert t < t_end, "Algorithm 1 never finished"
        est.update(t, *plant(t, f_t_d))
    return est.result, setpoints


# Table 5.1 worked by hand: the last multiple of k at or below mu_s F_N sticks; the next one slips and
# reads mu_k F_N, unless mu_k F_N is above that multiple (III, k = 0.55: 1.25005 > 1.1), in which case
# the kinetic reading is the maximum and the next (equal) reading is the drop.
TABLE = [  # F_N, k, mu_s, mu_k, expected F_T,max, expected periods until the end
    (5.0, 0.10, 0.36125, 0.19125, 1.80, 19),
    (5.0, 0.20, 0.36125, 0.19125, 1.80, 10),
    (5.0, 0.55, 0.36125, 0.19125, 1.65, 4),
    (20.0, 0.10, 0.36125, 0.19125, 7.20, 73),
    (20.0, 0.20, 0.36125, 0.19125, 7.20, 37),
    (20.0, 0.55, 0.36125, 0.19125, 7.15, 14),
    (5.0, 0.10, 0.30020, 0.25001, 1.50, 16),
    (5.0, 0.20, 0.30020, 0.25001, 1.40, 8),
    (5.0, 0.55, 0.30020, 0.25001, 5 * 0.25001, 4),
]


@pytest.mark.parametrize("f_n, k, mu_s, mu_k, f_t_max, periods", TABLE)
def test_table_5_1_arithmetic(f_n, k, mu_s, mu_k, f_t_max, periods):
    est = FrictionApproximation(normal_force=f_n, step=k)
    res, _ = run_closed_loop(est, CoulombPlant(mu_s, mu_k, f_n))
    assert res.slip_detected and res.reason == "slip"
    assert res.f_t_max == pytest.approx(f_t_max, abs=1e-9)
    assert res.mu_s == pytest.approx(f_t_max / f_n, abs=1e-12)
    assert res.f_n_at_max == f_n
    assert res.duration == pytest.approx(periods, abs=1e-9)      # 1 s periods, ends at the drop
    assert res.t_max == pytest.approx(periods - 1, abs=1e-9)
    assert len(res.measurements) == periods
    assert res.mu_s <= mu_s


def test_setpoint_is_a_staircase_of_k_measured_at_period_ends():
    est = FrictionApproximation(normal_force=5.0, step=0.25, period=0.5)
    res, setpoints = run_closed_loop(est, CoulombPlant(0.3, 0.1, 5.0))
    # 0.25, 0.5, ... 1.5 stick (1.5 = mu_s F_N exactly sticks), 1.75 slips -> reads 0.5 -> drop
    assert res.f_t_max == pytest.approx(1.5)
    assert res.duration == pytest.approx(3.5)
    assert [m.f_t_desired for m in res.measurements] == pytest.approx(
        [0.25 * i for i in range(1, 8)])
    assert [m.t for m in res.measurements] == pytest.approx([0.5 * i for i in range(1, 8)])
    # tick n (n = 1..) runs from (n-1)/RATE to n/RATE: ticks 1..500 at 0.25 N, 501..1000 at 0.5 N
    assert setpoints[0] == 0.25 and setpoints[499] == 0.25
    assert setpoints[500] == 0.5 and setpoints[999] == 0.5 and setpoints[1000] == 0.75


def test_hold_time_rides_over_a_noisy_dip():
    # k = 0.1, F_N = 5, mu_s = 0.4 (limit 2.0 N); the reading at t = 5 s dips to 0.35 < 0.4.
    plant = lambda: CoulombPlant(0.4, 0.2, 5.0, dips={5.0: 0.35})
    # no hold: the dip ends the run at t = 5 with the false maximum 0.4 N (t = 4 s)
    res0, _ = run_closed_loop(FrictionApproximation(5.0, 0.1), plant())
    assert res0.f_t_max == pytest.approx(0.4) and res0.duration == pytest.approx(5.0)
    # hold 3.5 s (ESCHER): increments go on, 0.6 N at t = 6 replaces the maximum; the true max 2.0 N
    # at t = 20, slip at t = 21 (reads 1.0 N), and the run ends 3.5 s after the max: t = 23.5
    res, setpoints = run_closed_loop(FrictionApproximation(5.0, 0.1, hold_time=3.5), plant())
    assert res.reason == "slip" and res.slip_detected
    assert res.f_t_max == pytest.approx(2.0) and res.t_max == pytest.approx(20.0)
    assert res.mu_s == pytest.approx(0.4)
    assert res.duration == pytest.approx(23.5)
    assert max(setpoints) == pytest.approx(2.4)   # periods 21..24 commanded 2.1 .. 2.4 N


def test_max_tangential_force_and_timeout_end_without_slip():
    # mu_s F_N = 10 N is never reached: 0.25, 0.5, 0.75, 1.0 N, then 1.25 N would exceed 1.0 N
    res, setpoints = run_closed_loop(
        FrictionApproximation(5.0, 0.25, max_tangential_force=1.0), CoulombPlant(2.0, 1.0, 5.0))
    assert res.reason == "max_tangential_force" and not res.slip_detected
    assert res.duration == pytest.approx(4.0) and max(setpoints) == pytest.approx(1.0)
    assert res.mu_s == pytest.approx(0.2)        # a lower bound: 1.0 N / 5 N
    res, _ = run_closed_loop(FrictionApproximation(5.0, 0.25, timeout=2.5),
                             CoulombPlant(2.0, 1.0, 5.0))
    assert res.reason == "timeout" and not res.slip_detected
    assert res.duration == pytest.approx(2.5) and res.f_t_max == pytest.approx(0.5)


def test_hold_time_with_max_tangential_force_holds_the_setpoint():
    # F_N = 5, mu_s F_N = 1.95 N, k = 0.5, cap 2.0 N: 0.5, 1.0, 1.5 stick, 2.0 slips (reads 1.0 N)
    # at t = 4; 2.5 N would pass the cap, so F_T,d stays 2.0 N until 3.5 s after the max (t = 6.5)
    res, setpoints = run_closed_loop(
        FrictionApproximation(5.0, 0.5, hold_time=3.5, max_tangential_force=2.0),
        CoulombPlant(0.39, 0.2, 5.0))
    assert res.reason == "slip" and res.slip_detected
    assert res.f_t_max == pytest.approx(1.5) and res.duration == pytest.approx(6.5)
    assert max(setpoints) == pytest.approx(2.0)


def test_lost_contact_and_no_static_friction():
    est = FrictionApproximation(5.0, 0.1)
    for n in range(1, 1001):
        est.update(n / RATE, 0.0, 0.0 if n == 1000 else 5.0)
    assert est.done and est.result.reason == "lost_contact" and not est.result.slip_detected
    # a contact that holds no tangential force at all (first reading 0 N): mu_s = 0 (line 2)
    est = FrictionApproximation(5.0, 0.1)
    for n in range(1, 1001):
        est.update(n / RATE, 0.0, 5.0)
    assert est.done and est.result.slip_detected and est.result.mu_s == 0.0


def test_offline_run_and_irregular_sample_times():
    # 300 Hz stream (period ends fall between samples): the measurement is the first sample at or
    # after each period end; F_T rises as a ramp 0.3 N/s (so the reading is 0.3 * t at that sample)
    # and falls to 0.2 N after t = 4.2 s. Maximum: the sample at or after t = 4 s, i.e. 1201/300 s.
    ts = np.arange(1, 3000) / 300.0
    samples = [(t, 0.3 * t if t < 4.2 else 0.2, 4.0) for t in ts]
    res = run_on_samples(samples, normal_force=4.0, step=0.3)
    assert res.t_max == pytest.approx(1200 / 300.0) or res.t_max == pytest.approx(1201 / 300.0)
    assert res.t_max >= 4.0
    assert res.mu_s == pytest.approx(0.3 * res.t_max / 4.0)
    assert res.duration == pytest.approx(5.0, abs=1 / 300.0)
    with pytest.raises(ValueError, match="ended before"):
        run_on_samples(samples[:100], normal_force=4.0, step=0.3)


def test_never_overestimates_and_matches_the_hand_formula():
    # estimate = max(floor(mu_s F_N / k) k, mu_k F_N) / F_N for the ideal plant (see TABLE note)
    rng = np.random.default_rng(3)
    for _ in range(60):
        mu_s = rng.uniform(0.1, 1.0)
        mu_k = rng.uniform(0.2, 1.0) * mu_s
        f_n = rng.uniform(1.0, 30.0)
        k = rng.uniform(0.05, 0.2) * mu_s * f_n
        res, _ = run_closed_loop(FrictionApproximation(f_n, k, period=0.05),
                                 CoulombPlant(mu_s, mu_k, f_n))
        stick = math.floor(mu_s * f_n / k + 1e-12) * k
        assert res.mu_s == pytest.approx(max(stick, mu_k * f_n) / f_n, rel=1e-9)
        assert mu_k * (1 - 1e-9) <= res.mu_s <= mu_s


def test_deterministic():
    a = run_closed_loop(FrictionApproximation(5.0, 0.2), CoulombPlant(0.30020, 0.25001, 5.0))[0]
    b = run_closed_loop(FrictionApproximation(5.0, 0.2), CoulombPlant(0.30020, 0.25001, 5.0))[0]
    assert a == b


@pytest.mark.parametrize("kwargs, word", [
    (dict(normal_force=0.0, step=0.1), "normal_force"),
    (dict(normal_force=-5.0, step=0.1), "normal_force"),
    (dict(normal_force=float("nan"), step=0.1), "normal_force"),
    (dict(normal_force=5.0, step=0.0), "step"),
    (dict(normal_force=5.0, step=-0.1), "step"),
    (dict(normal_force=5.0, step=float("nan")), "step"),
    (dict(normal_force=5.0, step=0.1, period=0.0), "period"),
    (dict(normal_force=5.0, step=0.1, period=float("inf")), "period"),
    (dict(normal_force=5.0, step=0.1, hold_time=-1.0), "hold_time"),
    (dict(normal_force=5.0, step=0.1, max_tangential_force=0.0), "max_tangential_force"),
    (dict(normal_force=5.0, step=0.1, timeout=float("nan")), "timeout"),
    (dict(normal_force="five", step=0.1), "normal_force"),
])
def test_bad_parameters_raise_naming_the_argument(kwargs, word):
    with pytest.raises(ValueError, match=word):
        FrictionApproximation(**kwargs)


def test_bad_samples_raise():
    est = FrictionApproximation(5.0, 0.1)
    est.update(0.5, 0.1, 5.0)
    with pytest.raises(ValueError, match="t must not decrease"):
        est.update(0.4, 0.1, 5.0)
    with pytest.raises(ValueError, match="f_t"):
        est.update(0.6, float("nan"), 5.0)
    with pytest.raises(RuntimeError, match="not finished"):
        est.result


def test_stop_ends_the_run_with_the_callers_reason():
    est = FrictionApproximation(5.0, 0.1)
    for n in range(1, 2501):
        est.update(n / RATE, 0.1 * (n // 1000 + 1), 5.0)   # reads 0.2 N at t = 1, 0.3 N at t = 2
    res = est.stop(2.5, "workspace")
    assert est.done and res.reason == "workspace" and not res.slip_detected
    assert res.f_t_max == pytest.approx(0.3) and res.duration == pytest.approx(2.5)
    assert est.update(2.6, 0.0, 5.0) is True and est.result is res      # finished: no change
    with pytest.raises(ValueError, match="reason"):
        FrictionApproximation(5.0, 0.1).stop(1.0, "")


def test_back_off_holds_the_force_measured_at_the_drop():
    """back_off=True (the ESCHER run): after the drop F_T,d goes down to the measured (kinetic)
    force instead of rising on; the estimate is the same maximum."""
    from escher_core.estimation.algorithm1 import FrictionApproximation
    est = FrictionApproximation(10.0, 1.0, period=1.0, hold_time=2.0, back_off=True)
    # sticks up to 4 N (mu_s 0.45), then slides at 3.2 N (mu_k 0.32)
    seen = []
    for i in range(1, 12):
        seen.append(est.setpoint)
        f_t = est.setpoint if est.setpoint <= 4.5 else 3.2
        if est.update(float(i), f_t, 10.0):
            break
    assert seen[:5] == [1.0, 2.0, 3.0, 4.0, 5.0]
    assert seen[5:] == [3.2]               # held at the drop's measured force until the hold ends
    assert est.result.mu_s == pytest.approx(0.4) and est.result.slip_detected


class RestickingPlant:
    """Stick-slip contact that sticks again: it slides, reading mu_k F_N, once F_T,d exceeds
    mu_s F_N, and sticks again (reading F_T,d) once F_T,d falls below mu_k F_N."""

    def __init__(self, mu_s, mu_k, f_n):
        self.mu_s, self.mu_k, self.f_n, self.sliding = mu_s, mu_k, f_n, False

    def __call__(self, t, f_t_desired):
        if not self.sliding and f_t_desired > self.mu_s * self.f_n:
            self.sliding = True
        elif self.sliding and f_t_desired < self.mu_k * self.f_n:
            self.sliding = False
        return (self.mu_k * self.f_n if self.sliding else f_t_desired), self.f_n


def test_fine_step_refines_after_the_coarse_maximum():
    """Table 5.1 I at k = 0.55 N (limit 1.80625 N): the coarse pass holds 1.65 N and slips at 2.2;
    F_T,d = 0 for one period; the fine pass rises from 1.65 by 0.1: 1.75 holds, 1.85 slips.
    7 periods for 1.75 N (-3.1 %), against 1.65 N (-8.7 %) coarse and 19 periods at k = 0.1."""
    est = FrictionApproximation(5.0, 0.55, hold_time=0.0, fine_step=0.1)
    res, setpoints = run_closed_loop(est, RestickingPlant(0.36125, 0.19125, 5.0))
    per_period = [setpoints[int(i * RATE)] for i in range(7)]
    assert per_period == pytest.approx([0.55, 1.10, 1.65, 2.20, 0.0, 1.75, 1.85])
    assert res.slip_detected and res.reason == "slip"
    assert res.f_t_max == pytest.approx(1.75) and res.mu_s == pytest.approx(0.35)
    assert res.duration == pytest.approx(7.0)
    assert [m.f_t_desired for m in res.measurements] == pytest.approx([0.55, 1.1, 1.65, 2.2, 1.75, 1.85])


def test_fine_step_finds_the_static_limit_behind_a_kinetic_maximum():
    """Table 5.1 III at k = 0.55 N: the coarse maximum is the kinetic reading 1.25005 N (error 16.7 %);
    the fine pass starts there and holds 1.45005 N below the 1.501 N limit (error 3.4 %)."""
    est = FrictionApproximation(5.0, 0.55, hold_time=0.0, fine_step=0.1)
    res, _ = run_closed_loop(est, RestickingPlant(0.30020, 0.25001, 5.0))
    assert res.f_t_max == pytest.approx(5 * 0.25001 + 0.2) and res.slip_detected
    assert res.mu_s < 0.30020


def test_fine_step_never_overestimates_and_resolves_to_the_fine_step():
    rng = np.random.default_rng(11)
    for _ in range(200):
        mu_s = rng.uniform(0.2, 0.9)
        mu_k = mu_s * rng.uniform(0.3, 0.95)
        f_n, k = rng.uniform(2.0, 30.0), rng.uniform(0.3, 3.0)
        fine = k * rng.uniform(0.05, 0.5)
        est = FrictionApproximation(f_n, k, hold_time=0.0, back_off=bool(rng.integers(2)), fine_step=fine)
        res, _ = run_closed_loop(est, RestickingPlant(mu_s, mu_k, f_n), t_end=2000.0)
        assert res.slip_detected
        assert mu_s * f_n - fine - 1e-9 <= res.f_t_max <= mu_s * f_n + 1e-9


@pytest.mark.parametrize("fine", [0.55, 1.0, -0.1, 0.0, math.nan])
def test_fine_step_must_be_positive_and_below_the_step(fine):
    with pytest.raises(ValueError, match="fine_step"):
        FrictionApproximation(5.0, 0.55, fine_step=fine)


def test_fine_pass_is_skipped_when_it_would_pass_the_force_limit():
    """A force sensor reading 0.6 N high: the coarse maximum reads 2.25 N (setpoint 1.65 N), 2.2 N
    slips. A fine pass would start at 2.35 N, above max_tangential_force 2.3 N, so the run ends on
    the coarse result (the limit is a safety bound)."""
    plant = RestickingPlant(0.36125, 0.19125, 5.0)

    def biased(t, f_t_desired):
        f_t, f_n = plant(t, f_t_desired)
        return f_t + 0.6, f_n

    est = FrictionApproximation(5.0, 0.55, hold_time=0.0, fine_step=0.1, max_tangential_force=2.3)
    res, setpoints = run_closed_loop(est, biased)
    assert max(setpoints) <= 2.3 and res.f_t_max == pytest.approx(2.25)
    assert res.reason == "slip" and res.slip_detected and res.duration == pytest.approx(4.0)

"""The fast method (escher_core.estimation.fast) on synthetic signals: a stick-slip plant whose
tangential force follows a first-order lag of the ramp until mu_s F_N, then drops to mu_k F_N,
with seeded, low-passed noise on both forces (no simulator)."""
import math

import numpy as np
import pytest

from escher_core.estimation.fast import FastEstimation, FastResult, effective_samples

RATE = 1000.0  # Hz


class NoisyStickSlip:
    """F_T follows F_T,d through a lag tau (s) while |F_T| <= mu_s F_N; then slides for good at
    mu_k F_N (the drop through the same lag). Noise: white of std `noise` N low-passed at
    `cutoff` Hz (correlated, as an observer's output), plus a bias on F_T."""

    def __init__(self, mu_s, mu_k, f_n, noise=0.0, seed=0, tau=0.01, cutoff=40.0, bias=0.0):
        self.mu_s, self.mu_k, self.f_n, self.tau = mu_s, mu_k, f_n, tau
        self.rng = np.random.default_rng(seed)
        self.alpha = 1.0 - math.exp(-2 * math.pi * cutoff / RATE)
        self.gain = noise * math.sqrt((2 - self.alpha) / self.alpha)   # keeps the filtered std
        self.noise, self.bias = noise, bias
        self.f_t, self.n_t, self.n_n, self.sliding = 0.0, 0.0, 0.0, False

    def __call__(self, f_t_desired):
        target = self.mu_k * self.f_n if self.sliding else f_t_desired
        self.f_t += (target - self.f_t) / RATE / self.tau
        if not self.sliding and self.f_t > self.mu_s * self.f_n:
            self.sliding = True
        if self.noise:
            self.n_t += self.alpha * (self.gain * self.rng.standard_normal() - self.n_t)
            self.n_n += self.alpha * (self.gain * self.rng.standard_normal() - self.n_n)
        speed = 0.05 if self.sliding else 0.0
        return self.f_t + self.n_t + self.bias, self.f_n + self.n_n, speed


def run(est, plant, t_end=30.0, use_speed=True):
    n = 0
    while not est.done:
        f_t, f_n, v = plant(est.setpoint)
        n += 1
        assert n / RATE < t_end, "the fast method never finished"
        est.update(n / RATE, f_t, f_n, v if use_speed else None)
    return est.result


@pytest.mark.parametrize("mu_s, mu_k", [(0.47, 0.35), (0.2731, 0.19), (0.8867, 0.62)])
def test_break_off_any_grid_within_the_resolution(mu_s, mu_k):
    est = FastEstimation(15.0, rate=6.0)
    r = run(est, NoisyStickSlip(mu_s, mu_k, 15.0))
    assert isinstance(r, FastResult) and r.reason == "slip" and r.slip_detected
    # noise-free: the line fit at the break is the ramp's value there to a sample's rise
    assert r.mu_s == pytest.approx(mu_s, abs=6.0 / RATE / 15.0 + 1e-4)
    assert r.mu_k == pytest.approx(mu_k, rel=0.01)
    # the noise window, the ramp to the break, the lag's detection delay, the kinetic phase
    assert r.duration < est.noise_time + mu_s * 15.0 / 6.0 + 0.1 + est.kinetic_settle + est.kinetic_window


def test_noise_bias_is_taken_out_and_the_estimate_is_within_one_percent():
    est = FastEstimation(15.0, rate=6.0)
    r = run(est, NoisyStickSlip(0.47, 0.35, 15.0, noise=0.05, seed=3, bias=0.2))
    assert abs(r.mu_s - 0.47) / 0.47 < 0.01
    assert 0 < r.mu_s_sigma < 0.01
    assert r.mu_k == pytest.approx(0.35, rel=0.02)
    assert r.mu_k_sigma > 0


def test_sigma_is_honest_over_seeded_noise():
    """The truth lies within 2 sigma in at least 90 % of 20 seeded runs, and sigma is not inflated
    (the spread of the estimates is at least half the mean sigma)."""
    mu_s, hits, estimates, sigmas = 0.5213, 0, [], []
    for seed in range(20):
        r = run(FastEstimation(15.0, rate=6.0), NoisyStickSlip(mu_s, 0.4, 15.0, noise=0.08, seed=seed))
        estimates.append(r.mu_s)
        sigmas.append(r.mu_s_sigma)
        hits += abs(r.mu_s - mu_s) <= 2 * r.mu_s_sigma
    assert hits >= 18, (estimates, sigmas)
    assert np.std(estimates) >= 0.5 * np.mean(sigmas)


def test_a_drop_without_hand_motion_is_not_a_break():
    """Noise dips are refused by the kinematic speed: no motion, no break (the ramp goes on to the
    force limit)."""
    class Dip(NoisyStickSlip):
        def __call__(self, f_t_desired):
            f_t, f_n, v = super().__call__(f_t_desired)
            return (f_t - 2.0 if 1.0 < self.clock < 1.05 else f_t), f_n, v

        clock = 0.0
    plant = Dip(0.6, 0.4, 15.0)
    est = FastEstimation(15.0, rate=6.0)
    n = 0
    while not est.done:
        n += 1
        plant.clock = n / RATE
        est.update(n / RATE, *plant(est.setpoint))
    assert est.result.mu_s == pytest.approx(0.6, abs=0.001)


def test_confirmation_holds_below_the_limit_and_a_break_is_a_full_estimate():
    est = FastEstimation(15.0, rate=20.0, confirm_mu=0.45, confirm_hold=0.3, noise_time=0.2)
    r = run(est, NoisyStickSlip(0.47, 0.35, 15.0))
    assert r.confirmed and r.reason == "confirmed" and not r.slip_detected
    assert r.duration <= 1.0
    est = FastEstimation(15.0, rate=20.0, confirm_mu=0.45, confirm_hold=0.3, noise_time=0.2)
    r = run(est, NoisyStickSlip(0.40, 0.30, 15.0))
    assert not r.confirmed and r.slip_detected and r.mu_s == pytest.approx(0.40, abs=0.002)


def test_effective_samples_of_a_correlated_series():
    rng = np.random.default_rng(1)
    white = rng.standard_normal(5000)
    assert effective_samples(white) == pytest.approx(5000, rel=0.1)
    smooth = np.convolve(white, np.ones(10) / 10, mode="valid")
    assert effective_samples(smooth) < 1000


@pytest.mark.parametrize("kwargs, word", [
    ({"normal_force": 0.0, "rate": 5.0}, "normal_force"),
    ({"normal_force": 15.0, "rate": -1.0}, "rate"),
    ({"normal_force": 15.0, "rate": 5.0, "min_drop_fraction": 1.5}, "min_drop_fraction"),
    ({"normal_force": 15.0, "rate": 5.0, "confirm_mu": 0.0}, "confirm_mu"),
    ({"normal_force": 15.0, "rate": float("nan")}, "rate"),
])
def test_bad_parameters_are_refused_by_name(kwargs, word):
    with pytest.raises(ValueError, match=word):
        FastEstimation(**kwargs)


def test_lost_contact_and_stop():
    est = FastEstimation(15.0, rate=5.0)
    est.update(0.001, 0.0, 15.0)
    assert est.update(0.002, 0.0, 0.0) and est.result.reason == "lost_contact"
    est = FastEstimation(15.0, rate=5.0)
    est.update(0.001, 0.0, 15.0)
    assert est.stop(0.002, "cancelled").reason == "cancelled"
    est = FastEstimation(15.0, rate=5.0)
    est.update(1.0, 0.0, 15.0)
    with pytest.raises(ValueError, match="t must not decrease"):
        est.update(0.5, 0.0, 15.0)


def test_methods_are_checked_by_name():
    from escher_core.estimation import METHODS, check_method
    assert check_method("fast") == "fast" and METHODS[0] == "steps"
    with pytest.raises(ValueError, match="accepted: steps, fast"):
        check_method("bisect")


def test_position_mode_break_from_the_palm_leaving_its_place():
    """The position mode (ESCHER): the palm's kinematic position is still to micrometres while the
    contact sticks and leaves at the break; F_T at the break is the ramp's line there, advanced by
    the filter lag; with 0.13 N of white noise (the realistic profile's ankle sensors) the
    estimate is within 1 % and its sigma covers the error in >= 90 % of 20 seeded runs; mu_k
    is the kinetic force plus the momentum's change (a body accelerating while the hand slides)."""
    mu_s, mu_k, f_n, lag, rate = 0.4711, 0.35, 15.0, 0.005, 8.0
    hits, errors = 0, []
    for seed in range(20):
        rng = np.random.default_rng(seed)
        est = FastEstimation(f_n, rate=rate, noise_time=0.5, lag=lag, tared=True)
        t, true_ft, slid, t_slip, p_cog = 0.0, 0.0, False, None, 0.0
        while not est.done:
            t = round(t + 0.001, 9)
            true_ft = mu_k * f_n if slid else est.setpoint
            if not slid and true_ft > mu_s * f_n:
                slid, t_slip = True, t
            seen = (est.setpoint - rate * lag if not slid else mu_k * f_n - 0.5)  # the lagged ramp
            position = 0.0 if not slid else 0.5 * 2.0 * (t - t_slip) ** 2            # m, 2 m/s^2
            p_cog += 0.5 * 0.001 if slid else 0.0        # the body's momentum grows 0.5 N s/s
            est.update(t, seen + 0.13 * rng.standard_normal(), f_n + 0.1 * rng.standard_normal(),
                       slip_position=position, momentum=p_cog)
        r = est.result
        errors.append(r.mu_s / mu_s - 1)
        hits += abs(r.mu_s - mu_s) <= 2 * r.mu_s_sigma
        assert r.reason == "slip" and r.mu_k == pytest.approx(mu_k, rel=0.02)
    assert max(abs(e) for e in errors) < 0.01 and hits >= 18, errors


def _yield_then_slide(est: FastEstimation, t_leave: float, mu_s: float, f_n: float) -> float:
    """Drive `est` with a noise-free ramp whose palm yields 6 um against the push from t_leave
    (s), then slides with it through its start place at 1 m/s^2 (ESCHER's palm in a recorded run);
    the true F_T stops rising at t_leave, at mu_s f_n. Returns the true break time (s)."""
    t = 0.0
    while not est.done:
        t = round(t + 0.001, 9)
        f_t = min(est.setpoint, mu_s * f_n)
        dt = t - t_leave
        position = 0.0 if dt <= 0 else (-6e-6 * math.sin(math.pi * dt / 0.02) if dt < 0.02
                                       else 0.5 * 1.0 * (dt - 0.02) ** 2)
        est.update(t, f_t, f_n, slip_position=position)
    return t_leave


def test_position_mode_a_palm_passing_back_through_its_place_is_not_still_again():
    """A palm that leaves its place against the push and passes back through it as it slides is
    not still there (restick_samples in a row are needed): the break is where it first left, so
    F_T at the break is mu_s F_N (within the ramp's 1 ms resolution), not the ramp's line 20 ms later."""
    mu_s, f_n, rate = 0.47, 15.0, 10.0
    est = FastEstimation(f_n, rate=rate, noise_time=0.5, tared=True)
    t_leave = 0.5 + mu_s * f_n / rate                  # the ramp reaches mu_s F_N here
    _yield_then_slide(est, t_leave, mu_s, f_n)
    assert est.result.reason == "slip"
    assert est.result.mu_s == pytest.approx(mu_s, rel=0.003)
    with pytest.raises(ValueError, match="restick_samples must be an integer >= 1"):
        FastEstimation(f_n, rate=rate, restick_samples=0)

"""The CoG-acceleration fusion of eq. 5.3 (thesis 5.4.1): the IMU's weight measured in the
calibration second is the minimum-variance one, and it beats the thesis's equal fusion."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from escher_core.friction.cog_acceleration import (CogAcceleration, imu_weight_from_setting,
                                                   inverse_variance_weight)
from escher_core.friction.config import EstimatorConfig

DT = 0.001        # s
SWAY = 0.002      # m/s^2, amplitude of the true CoG sway (0.5 Hz)


def simulate(imu_std: float, vcom_std: float, imu_weight: float | None, seconds: float = 3.0,
             seed: int = 3) -> tuple[CogAcceleration, np.ndarray]:
    """1 s calibration, then the rest; returns the filter and the error of its 0.25 s window mean
    of each later second (m/s^2, per axis): what Algorithm 1 reads, times the robot's mass."""
    rng = np.random.default_rng(seed)
    cog = CogAcceleration(DT, imu_weight=imu_weight)
    cog.start_calibration()
    n = int(seconds / DT)
    t = np.arange(n) * DT
    a_true = SWAY * np.sin(2 * math.pi * 0.5 * t)[:, None] * np.array([1.0, 0.5, 0.2])
    v_true = np.cumsum(a_true, axis=0) * DT
    bias = np.array([0.01, -0.01, 0.02])
    out = np.zeros((n, 3))
    for i in range(n):
        if i == 1000:
            cog.finish_calibration()
        specific_force = a_true[i] - np.array([0.0, 0.0, -9.81]) + bias + rng.normal(0.0, imu_std, 3)
        vcom = v_true[i] + rng.normal(0.0, vcom_std, 3)
        out[i] = cog(specific_force, np.eye(3), vcom, t[i])
    errors = [out[k - 250:k].mean(axis=0) - a_true[k - 250:k].mean(axis=0) for k in range(2000, n + 1, 1000)]
    return cog, np.array(errors)


def rms(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x ** 2)))


def test_a_noisy_imu_gets_a_small_weight_and_the_fusion_beats_the_equal_one():
    # the IMU noise of the box scene (0.02 m/s^2), kinematics from a 1e-6 m/s velocity noise:
    # measured 5e-5 against 6e-4 m/s^2 rms (seed 3), i.e. 0.004 N against 0.05 N on 77 kg
    cog, err = simulate(imu_std=0.02, vcom_std=1e-6, imu_weight=None, seconds=6.0)
    assert np.all(cog.imu_weight < 0.2)
    _, err_equal = simulate(imu_std=0.02, vcom_std=1e-6, imu_weight=0.5, seconds=6.0)
    assert rms(err) < 0.3 * rms(err_equal)


def test_noisy_kinematics_shift_the_weight_to_the_imu():
    # a 2e-4 m/s velocity noise differentiates to 0.28 m/s^2 before the 10 Hz low-pass; the IMU's
    # bias is calibrated against those kinematics, so the fusion is then about as good as 0.5
    cog, err = simulate(imu_std=0.002, vcom_std=2e-4, imu_weight=None, seconds=6.0)
    assert cog.imu_weight.mean() > 0.5
    _, err_equal = simulate(imu_std=0.002, vcom_std=2e-4, imu_weight=0.5, seconds=6.0)
    assert rms(err) < 1.25 * rms(err_equal)


def test_weights_are_the_inverse_variance_ones():
    assert inverse_variance_weight(np.array([1.0, 3.0, 0.0]), np.array([1.0, 1.0, 0.0])) == \
        pytest.approx([0.5, 0.25, 0.5])


def test_a_fixed_weight_is_kept_through_the_calibration():
    cog, _ = simulate(imu_std=0.02, vcom_std=1e-6, imu_weight=0.5, seconds=1.5)
    assert cog.imu_weight == pytest.approx([0.5, 0.5, 0.5])


@pytest.mark.parametrize("bad", [1.5, -0.2, math.nan])
def test_a_weight_outside_0_1_is_refused_with_what_is_accepted(bad):
    with pytest.raises(ValueError, match=r"must be in \[0, 1\]"):
        replace(EstimatorConfig.load().observer(), imu_weight=bad)
    with pytest.raises(ValueError, match=r"must be in \[0, 1\]"):
        EstimatorConfig.load().observer(bad)
    with pytest.raises(ValueError, match=r"must be in \[0, 1\]"):
        imu_weight_from_setting(bad)


def test_the_setting_minus_one_means_measured():
    assert imu_weight_from_setting(-1.0) is None
    assert imu_weight_from_setting(0.5) == 0.5


def test_a_bag_keeps_the_fusion_it_was_recorded_with():
    """escher bag estimate re-runs a run with its recorded setting; bags from before the
    imu_weight_setting field came from estimators with the thesis's equal fusion."""
    from types import SimpleNamespace

    from escher_core.friction.offline import recorded_observer
    config = EstimatorConfig.load()
    assert recorded_observer(SimpleNamespace(), config).imu_weight == 0.5
    assert recorded_observer(SimpleNamespace(imu_weight_setting=-1.0), config).imu_weight is None
    assert recorded_observer(SimpleNamespace(imu_weight_setting=0.25), config).imu_weight == 0.25


def test_below_the_crossover_the_estimate_follows_the_imu():
    """A slow difference between the IMU and the kinematics after the calibration (a tilt error
    of the orientation growing at 0.01 m/s^2 per s) is followed by the crossover's estimate and
    not by the fusion alone (which follows the kinematics with its small measured weight)."""
    def run(crossover_hz: float) -> float:
        cog = CogAcceleration(DT, imu_weight=0.05, crossover_hz=crossover_hz)
        cog.start_calibration()
        for i in range(1000):
            cog(np.array([0.0, 0.0, 9.81]), np.eye(3), np.zeros(3), i * DT)
        cog.finish_calibration()
        for i in range(1000, 6000):      # 5 s of a slow ramp on the IMU's x axis
            out = cog(np.array([0.01 * (i - 1000) * DT, 0.0, 9.81]), np.eye(3), np.zeros(3), i * DT)
        return float(out[0])
    # the ramp is 0.05 m/s^2 at the end; a 0.3 Hz first order lags it by 0.01 * 1/(2 pi 0.3) = 0.005
    assert run(0.3) == pytest.approx(0.045, abs=0.003)
    assert run(0.0) == pytest.approx(0.05 * 0.05, abs=0.001)


@pytest.mark.parametrize("bad", [-0.1, math.nan, math.inf])
def test_a_crossover_that_is_not_a_frequency_is_refused(bad):
    with pytest.raises(ValueError, match=r"crossover_hz = .* is not accepted: 0 \(off\) or a finite number > 0"):
        CogAcceleration(DT, crossover_hz=bad)

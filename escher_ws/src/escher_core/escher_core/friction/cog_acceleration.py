"""CoG acceleration for eq. 5.3 (thesis 5.4.1): a fusion of the Kalman-filtered IMU acceleration
and the CoG acceleration from the kinematics (joint states + base odometry)."""
from __future__ import annotations

import math

import numpy as np

from escher_core.friction.filters import LowPass, RandomWalkKalman
from escher_core.friction.hand_force import GRAVITY

THESIS_IMU_WEIGHT = 0.5   # thesis 5.4.1: "an equal fusion" of the two estimates
MEASURED_IMU_WEIGHT = -1.0  # the setting (ROS parameter, FrictionEstimate field) for "measure it"


def moving_mean(x: np.ndarray, n: int) -> np.ndarray:
    """Means of every n consecutive rows of x (len(x) - n + 1 rows)."""
    c = np.cumsum(np.vstack([np.zeros((1, x.shape[1])), x]), axis=0)
    return (c[n:] - c[:-n]) / n


def noise_variances(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-axis noise variances of two simultaneous estimates (rows: samples) of one signal with
    independent noises: the signal's own variance is their covariance, so var(noise_a) =
    var(a) - cov(a, b), and likewise for b (clipped at 0)."""
    da, db = a - a.mean(axis=0), b - b.mean(axis=0)
    cov = (da * db).mean(axis=0)
    return np.maximum((da * da).mean(axis=0) - cov, 0.0), np.maximum((db * db).mean(axis=0) - cov, 0.0)


def check_imu_weight(imu_weight: float | None) -> None:
    """ValueError unless imu_weight is None (measured) or in [0, 1]."""
    if imu_weight is not None and not 0.0 <= imu_weight <= 1.0:
        raise ValueError(f"imu_weight = {imu_weight} is not accepted: it must be in [0, 1] (0.5 = the "
                         "thesis's equal fusion), or None / the setting -1 (measured in the calibration)")


def imu_weight_from_setting(value: float) -> float | None:
    """A numeric imu_weight setting as CogAcceleration takes it: -1 -> None (measured), [0, 1] kept."""
    if value == MEASURED_IMU_WEIGHT:
        return None
    check_imu_weight(value)
    return float(value)


def inverse_variance_weight(var_imu: np.ndarray, var_kin: np.ndarray) -> np.ndarray:
    """Per-axis weight of the IMU in the minimum-variance fusion of two unbiased estimates,
    w = var_kin / (var_imu + var_kin); the thesis's 0.5 where both variances are zero."""
    total = var_imu + var_kin
    return np.where(total > 0, var_kin / np.where(total > 0, total, 1.0), THESIS_IMU_WEIGHT)


class CogAcceleration:
    """xdd_cog (m/s^2, world) = w KF(R_imu f_imu + g - b) + (1 - w) LP(d/dt vcom), per axis.

    b is the IMU's accelerometer bias, estimated while `calibrating` is set (the robot quasi-static)
    as the mean of (R_imu f_imu + g) - d/dt vcom: the kinematic acceleration has no bias, so over a
    calm second the difference averages to the bias. Beyond the thesis (its fusion keeps the bias:
    0.02 m/s^2 on 77 kg is 0.8 N of hand force).

    w: `imu_weight` when given (0.5 is the thesis's equal fusion); None (the default) measures it in
    the same calm second. Algorithm 1 reads the mean force over `window` s, so what counts is the
    noise of each estimate's `window` mean. Over the calibration second, per axis, the variance of
    those means minus the two estimates' covariance (the true sway both see) is each one's noise
    variance (`noise_variances`), and w = var_kin / (var_imu + var_kin) is the minimum-variance
    fusion (`inverse_variance_weight`).
    Until a calibration has finished, w = 0.5. Beyond the thesis: in the simulation the joint states
    and odometry are noise-free, so w comes out near 0 and the estimate follows the kinematics; a
    robot whose base velocity is estimated would measure a larger w.

    crossover_hz > 0 (beyond the thesis; issue 15): below it the estimate follows the IMU,
    fused + LP(a_imu - fused) (a first-order low-pass at crossover_hz: complementary filtering).
    The IMU's specific force is turned into the world by the same estimated orientation as the
    ankle forces of eq. 5.3, so a tilt error of that orientation cancels between the two (the
    kinematic acceleration, gravity-free, cannot cancel it: 0.1 mrad of tilt is 0.075 N at the hand
    for a 77 kg robot); the IMU's noise below the crossover is small (0.3 Hz: 0.05 N). 0 = the
    fusion alone (the thesis's).

    imu_std: IMU specific-force noise (m/s^2); jerk_std: the Kalman model's random-walk rate
    (m/s^3); kinematic_cutoff_hz: low-pass of the finite-differenced CoM velocity.
    """

    def __init__(self, dt: float, imu_std: float = 0.05, jerk_std: float = 20.0,
                 kinematic_cutoff_hz: float = 10.0, imu_weight: float | None = None,
                 window: float = 0.25, crossover_hz: float = 0.0):
        check_imu_weight(imu_weight)
        if not (math.isfinite(crossover_hz) and crossover_hz >= 0):
            raise ValueError(f"crossover_hz = {crossover_hz} is not accepted: 0 (off) or a finite number > 0 (Hz)")
        self.crossover = LowPass(crossover_hz, dt) if crossover_hz > 0 else None
        self.dt = dt
        self.imu_filter = RandomWalkKalman(imu_std, jerk_std, dt)
        self.kinematic_filter = LowPass(kinematic_cutoff_hz, dt)
        self.previous_vcom: np.ndarray | None = None
        self.previous_t: float | None = None
        self.calibrating = False
        self.bias = np.zeros(3)
        self.fixed_weight = imu_weight
        self.window_ticks = max(1, int(round(window / dt)))
        self.imu_weight = np.full(3, THESIS_IMU_WEIGHT if imu_weight is None else imu_weight)
        self._bias_sum = np.zeros(3)
        self._bias_n = 0
        self._samples: dict[str, list[np.ndarray]] = {"imu": [], "kin": []}

    def start_calibration(self) -> None:
        self.calibrating, self._bias_sum, self._bias_n = True, np.zeros(3), 0
        self._samples = {"imu": [], "kin": []}

    def finish_calibration(self) -> np.ndarray:
        """Fix the bias (m/s^2, world) and, unless imu_weight was given, the fusion weight from the
        calibration samples; returns the bias."""
        self.calibrating = False
        if self._bias_n:
            self.bias = self._bias_sum / self._bias_n
            self.imu_filter.x = None if self.imu_filter.x is None else self.imu_filter.x - self.bias
        if self.crossover is not None:
            self.crossover.y = np.zeros(3)   # the bias makes the IMU's mean the kinematic one
        n = len(self._samples["kin"])
        if self.fixed_weight is None and n > 1:
            window = min(self.window_ticks, n // 2 or 1)
            self.imu_weight = inverse_variance_weight(*noise_variances(
                moving_mean(np.array(self._samples["imu"]), window),
                moving_mean(np.array(self._samples["kin"]), window)))
        self._samples = {"imu": [], "kin": []}
        return self.bias

    def __call__(self, specific_force: np.ndarray, imu_rotation: np.ndarray, vcom: np.ndarray,
                 t: float | None = None) -> np.ndarray:
        """One tick at sim time t (s): the difference quotient uses the real tick spacing, so a
        missed tick (a loaded subscriber) does not turn into an acceleration spike."""
        raw_imu = imu_rotation @ np.asarray(specific_force) + GRAVITY
        vcom = np.asarray(vcom, dtype=float)
        dt = self.dt if t is None or self.previous_t is None or t <= self.previous_t else t - self.previous_t
        first = self.previous_vcom is None
        raw = np.zeros(3) if first else (vcom - self.previous_vcom) / dt
        self.previous_vcom, self.previous_t = vcom.copy(), t
        if self.calibrating:
            self._bias_sum += raw_imu - raw
            self._bias_n += 1
        a_imu = self.imu_filter(raw_imu - self.bias)
        a_kin = self.kinematic_filter(raw)
        if self.calibrating and not first:    # the first tick has no difference quotient yet
            self._samples["imu"].append(a_imu.copy())
            self._samples["kin"].append(a_kin.copy())
        w = self.imu_weight
        fused = w * a_imu + (1.0 - w) * a_kin
        if self.crossover is None:
            return fused
        return fused + self.crossover(a_imu - fused)

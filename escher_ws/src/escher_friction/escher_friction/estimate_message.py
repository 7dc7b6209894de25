"""The FrictionEstimate message of a run's output (progress and result), filled once here."""
from __future__ import annotations

import math

from escher_interfaces.msg import FrictionEstimate

from escher_core.friction.cog_acceleration import MEASURED_IMU_WEIGHT
from escher_core.friction.observer import ORIENTATIONS
from escher_core.friction.run import EstimationRun, RunOutput, uncertainty


def fill_estimate(msg: FrictionEstimate, run: EstimationRun, out: RunOutput, ticks: int = 0,
                  dropped: int = 0) -> FrictionEstimate:
    p, r = out.progress, run.request
    msg.hand, msg.f_t_desired, msg.f_n_desired = r.hand, p.f_t_desired, p.f_n_desired
    msg.f_t, msg.f_n, msg.mu, msg.mu_s = p.f_t, p.f_n, p.mu, p.mu_s
    msg.f_t_max, msg.f_n_at_max, msg.t_max, msg.elapsed = p.f_t_max, p.f_n_at_max, p.t_max, p.elapsed
    msg.slip_detected, msg.phase = p.slip_detected, p.phase
    msg.start_time, msg.step, msg.step_period = run.t0, r.step, r.step_period
    msg.hold_time, msg.max_tangential_force, msg.direction = r.hold_time, r.max_tangential_force, r.direction
    msg.fine_step = r.fine_step
    msg.ticks, msg.dropped_ticks = ticks, dropped
    setting = run.observer.cog.fixed_weight
    msg.imu_weight_setting = MEASURED_IMU_WEIGHT if setting is None else float(setting)
    msg.imu_weight = [float(w) for w in run.observer.cog.imu_weight]
    msg.orientation_source = ORIENTATIONS["estimate" if run.observer.estimated_orientation else "imu"]
    msg.force_tare = run.observer.tare.enabled
    msg.imu_crossover_hz = float(run.observer.config.crossover_hz)
    msg.method, msg.ramp_rate, msg.surface_id = r.method, r.ramp_rate, r.surface_id
    msg.conservative_sigmas, msg.calibration_time = r.conservative_sigmas, r.calibration_time
    msg.fast_force_cutoff_hz = r.fast_force_cutoff_hz
    msg.mu_s_sigma, msg.mu_k_estimate, msg.mu_k_sigma = uncertainty(out.result)
    stored = run.stored
    msg.stored_mu_s, msg.stored_mu_s_sigma, msg.stored_mu_k, msg.stored_mu_k_sigma = (
        (math.nan,) * 4 if stored is None else
        (float(stored.mu_s), float(stored.mu_s_sigma), float(stored.mu_k), float(stored.mu_k_sigma)))
    msg.confirm_sigmas, msg.confirm_margin, msg.confirm_ramp_rate = r.confirm_sigmas, r.confirm_margin, r.confirm_ramp_rate
    msg.confirm_calibration_time, msg.confirm_hold_time = r.confirm_calibration_time, r.confirm_hold_time
    return msg

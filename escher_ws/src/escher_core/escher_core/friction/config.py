"""The friction estimator's parameters (config/friction_estimator.yaml: defaults, units, ranges)
as the core uses them: the defaults a request's unset fields take, the observer's filter settings."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from escher_core.friction.cog_acceleration import imu_weight_from_setting
from escher_core.friction.observer import ObserverConfig
from escher_core.friction.run import EstimationRequest
from escher_core.params import FromParameters


@dataclass(frozen=True)
class EstimatorConfig(FromParameters):
    """Every field is a parameter of config/friction_estimator.yaml (descriptions and units there)."""

    NODE: ClassVar[str] = "friction_estimator"

    default_step_period: float
    default_hold_time: float
    default_max_tangential_force: float
    timeout: float
    ramp_down_time: float
    force_cutoff_hz: float
    dt: float
    imu_weight: float
    orientation_source: str
    force_tare: bool
    imu_crossover_hz: float
    progress_rate: float
    controller_node: str
    probe_friction: float
    sensor_timeout: float
    tick_horizon: float
    default_ramp_rate: float
    fast_calibration_time: float
    fast_force_cutoff_hz: float
    surface_memory: str
    confirm_sigmas: float
    confirm_margin: float
    confirm_ramp_rate: float
    confirm_calibration_time: float
    confirm_hold_time: float
    contact_loss_fraction: float
    contact_loss_time: float

    def __post_init__(self) -> None:
        super().__post_init__()
        imu_weight_from_setting(self.imu_weight)     # -1 or [0, 1] (ValueError otherwise)

    def observer(self, imu_weight_setting: float | None = None, orientation: str | None = None,
                 force_tare: bool | None = None, crossover_hz: float | None = None) -> ObserverConfig:
        """The eq. 5.3 observer's settings; a given `imu_weight_setting` (-1 or [0, 1]),
        `orientation` ("estimate", "imu"), `force_tare` or `crossover_hz` replaces the parameter
        (a recorded run's)."""
        setting = self.imu_weight if imu_weight_setting is None else imu_weight_setting
        return ObserverConfig(dt=self.dt, force_cutoff_hz=self.force_cutoff_hz,
                              imu_weight=imu_weight_from_setting(setting),
                              orientation=self.orientation_source if orientation is None else orientation,
                              force_tare=self.force_tare if force_tare is None else bool(force_tare),
                              crossover_hz=self.imu_crossover_hz if crossover_hz is None else float(crossover_hz))

    def request(self, hand: str, normal_force: float, step: float, step_period: float = 0.0,
                hold_time: float = -1.0, max_tangential_force: float = 0.0, direction: str = "",
                start_time: float = 0.0, fine_step: float = 0.0, method: str = "",
                ramp_rate: float = 0.0, conservative_sigmas: float = 0.0,
                surface_id: str = "") -> EstimationRequest:
        """An EstimateFriction request (the .srv's fields) with the defaults applied: a step_period,
        max_tangential_force or ramp_rate of 0, a negative hold_time, an empty direction or method
        selects the default (the direction's is "y", thesis 5.4.1; the method's "steps")."""
        hold = hold_time if (hold_time >= 0 or math.isnan(hold_time)) else self.default_hold_time
        return EstimationRequest(
            hand=hand, normal_force=normal_force, step=step,
            step_period=step_period if step_period != 0 else self.default_step_period, hold_time=hold,
            max_tangential_force=max_tangential_force if max_tangential_force != 0 else self.default_max_tangential_force,
            direction=direction or "y", timeout=self.timeout, ramp_down_time=self.ramp_down_time,
            start_time=start_time, fine_step=fine_step, method=method or "steps",
            ramp_rate=ramp_rate if ramp_rate != 0 else self.default_ramp_rate,
            conservative_sigmas=conservative_sigmas, surface_id=surface_id,
            contact_loss_fraction=self.contact_loss_fraction, contact_loss_time=self.contact_loss_time,
            **(self.fast_settings() if method == "fast" else {}))

    def fast_settings(self) -> dict:
        """The fast method's calibration time and F/T low-pass (EstimationRequest fields)."""
        return {"calibration_time": self.fast_calibration_time,
                "fast_force_cutoff_hz": self.fast_force_cutoff_hz, "confirm_sigmas": self.confirm_sigmas,
                "confirm_margin": self.confirm_margin,
                "confirm_ramp_rate": self.confirm_ramp_rate,
                "confirm_calibration_time": self.confirm_calibration_time,
                "confirm_hold_time": self.confirm_hold_time}

    def request_from_service(self, srv) -> EstimationRequest:
        """request() from an EstimateFriction request message."""
        return self.request(srv.hand, srv.normal_force, srv.step, srv.step_period, srv.hold_time,
                            srv.max_tangential_force, srv.direction, srv.start_time, srv.fine_step,
                            srv.method, srv.ramp_rate, srv.conservative_sigmas, srv.surface_id)

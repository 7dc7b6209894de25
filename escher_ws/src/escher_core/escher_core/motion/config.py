"""Parameters of the motion manager (SI units), from its definition file config/motion_manager.yaml
(escher_core.params: defaults, descriptions, ranges); the rules between parameters are here."""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from escher_core.motion.behavior import NOT_SUPPORTED, STEPPING, WALKING, normalize_behavior
from escher_core.params import FromParameters


@dataclass(frozen=True)
class MotionConfig(FromParameters):
    """Every field is a parameter of config/motion_manager.yaml (descriptions and units there)."""

    NODE: ClassVar[str] = "motion_manager"

    initial_behavior: str
    auto_stand_time: float
    default_normal_force: float
    max_normal_force: float
    load_ramp_time: float
    max_hand_force_rate: float
    hand_task_weight_free: float
    hand_task_weight_contact: float
    slip_velocity_threshold: float
    slip_debounce_time: float
    support_region_rate: float
    support_position_tolerance: float
    support_angle_tolerance: float
    com_outside_margin: float
    fall_dcm_margin: float
    fall_tilt_limit: float
    fall_debounce_time: float
    fall_detection_in_joint_hold: bool
    stable_dcm_margin: float
    stable_tilt_limit: float
    min_stand_time: float
    state_timeout: float

    def __post_init__(self) -> None:
        super().__post_init__()
        init = normalize_behavior(self.initial_behavior)
        if init in NOT_SUPPORTED or init in ("fall", "multi_contact") or init in WALKING | STEPPING:
            raise ValueError(f"parameter initial_behavior cannot be {init!r}; accepted: stand_prep, idle")
        object.__setattr__(self, "initial_behavior", init)
        if self.default_normal_force > self.max_normal_force:
            raise ValueError("parameter default_normal_force must be <= max_normal_force")

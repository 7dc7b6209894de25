"""Parameters of the motion manager (SI units), validated; the node reads them from
config/motion_manager.yaml (`motion_manager: ros__parameters: ...`)."""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

from escher_core.motion.behavior import NOT_SUPPORTED, normalize_behavior


@dataclass(frozen=True)
class MotionConfig:
    initial_behavior: str = "stand_prep"
    auto_stand_time: float = -1.0          # s; >= 0: request stand from stand_prep at this time; < 0 off
    # multi-contact loading (4.3.2)
    default_normal_force: float = 15.0     # N, used when set_contact gives normal_force = 0
    max_normal_force: float = 50.0         # N, largest accepted hand normal force
    load_ramp_time: float = 1.5            # s, >= 1: loading and deloading take at least this long
    max_hand_force_rate: float = 20.0      # N/s, arm force-rate limit of the normal-force ramp
    hand_task_weight_free: float = 0.1     # task weight scale of a hand not in contact, [0, 1]
    hand_task_weight_contact: float = 1.0  # task weight scale of a loaded hand, [0, 1]
    # slip safeguard (4.3.2)
    slip_velocity_threshold: float = 0.1   # m/s, hand speed that ends multi-contact on that hand
    slip_debounce_time: float = 0.02       # s the speed must stay above the threshold
    # fall detection
    fall_dcm_margin: float = 0.05          # m, DCM this far outside the support polygon -> fall
    fall_tilt_limit: float = 0.6           # rad, base tilt from vertical -> fall
    fall_debounce_time: float = 0.05       # s a fall condition must hold
    fall_detection_in_joint_hold: bool = False  # also detect falls in stand_prep / idle
    # "stable stand" guard for entering stand and the complex states (3.2.1)
    stable_dcm_margin: float = 0.01        # m, DCM at least this far inside the support polygon
    stable_tilt_limit: float = 0.2         # rad
    min_stand_time: float = 0.5            # s in stand before a complex state may be entered
    state_timeout: float = 0.5             # s, an older state estimate counts as none

    def __post_init__(self) -> None:
        def num(name: str, lo: float | None = None, lo_open: bool = False, hi: float | None = None):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"motion parameter {name} must be a finite number, got {v!r}")
            if lo is not None and (v <= lo if lo_open else v < lo):
                raise ValueError(f"motion parameter {name} must be {'>' if lo_open else '>='} {lo}, got {v}")
            if hi is not None and v > hi:
                raise ValueError(f"motion parameter {name} must be <= {hi}, got {v}")
            object.__setattr__(self, name, float(v))

        init = normalize_behavior(self.initial_behavior)
        if init in NOT_SUPPORTED or init in ("fall", "multi_contact"):
            raise ValueError(f"motion parameter initial_behavior cannot be {init!r}; use stand_prep or idle")
        object.__setattr__(self, "initial_behavior", init)
        num("auto_stand_time")
        num("default_normal_force", 0.0, True)
        num("max_normal_force", 0.0, True)
        if self.default_normal_force > self.max_normal_force:
            raise ValueError("motion parameter default_normal_force must be <= max_normal_force")
        num("load_ramp_time", 1.0)
        num("max_hand_force_rate", 0.0, True)
        num("hand_task_weight_free", 0.0, hi=1.0)
        num("hand_task_weight_contact", 0.0, hi=1.0)
        num("slip_velocity_threshold", 0.0, True)
        num("slip_debounce_time", 0.0)
        num("fall_dcm_margin", 0.0)
        num("fall_tilt_limit", 0.0, True, math.pi)
        num("fall_debounce_time", 0.0)
        if not isinstance(self.fall_detection_in_joint_hold, bool):
            raise ValueError("motion parameter fall_detection_in_joint_hold must be true or false")
        num("stable_dcm_margin")
        num("stable_tilt_limit", 0.0, True, math.pi)
        num("min_stand_time", 0.0)
        num("state_timeout", 0.0, True)

    @classmethod
    def from_mapping(cls, values: dict) -> "MotionConfig":
        """From a parameter dict; unknown names raise ValueError listing the accepted ones."""
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f"unknown motion parameters {unknown}; accepted: {sorted(known)}")
        return cls(**values)


PARAMETER_NAMES: tuple[str, ...] = tuple(f.name for f in fields(MotionConfig))

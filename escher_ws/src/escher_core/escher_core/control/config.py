"""Momentum controller parameters: defaults, loading from config/momentum_controller.yaml.

The YAML is a ROS 2 parameter file (`momentum_controller: ros__parameters: ...`); nested keys
are the dotted ROS parameter names (`weights.contact`).  `ControllerConfig.flat()` gives that
dotted dictionary (what the node declares) and `ControllerConfig.from_flat()` takes one back.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass, field, fields, is_dataclass
from pathlib import Path

import yaml

from escher_core import paths


@dataclass
class Friction:
    """mu of each contact (escher_core.model.names.CONTACTS), its inner pyramid."""
    left_foot: float = 0.8
    right_foot: float = 0.8
    left_hand: float = 0.2
    right_hand: float = 0.2


@dataclass
class Dcm:
    omega: float = 0.0         # 1/s; 0 = sqrt(g / CoM height) at handover
    k_xi: float = 4.0          # 1/s
    k_xi_z: float = 6.0        # 1/s
    com_ramp_time: float = 3.0  # s


@dataclass
class Weights:
    momentum_linear: float = 10.0
    momentum_angular: float = 0.1
    pelvis_orientation: float = 10.0
    contact: float = 1000.0
    hand_wrench: float = 1.0
    hand_torque: float = 0.01
    posture: float = 1.0
    posture_legs: float = 1e-4
    swing_foot: float = 100.0
    swing_foot_rotation: float = 30.0
    hand_pose: float = 30.0
    hand_pose_rotation: float = 10.0
    look: float = 10.0
    lambda_qdd: float = 1e-4
    lambda_rho: float = 1e-6


@dataclass
class Gains:
    pelvis_kp: float = 100.0
    pelvis_kd: float = 20.0
    angular_momentum_kd: float = 2.0
    posture_kp: float = 100.0
    posture_kd: float = 20.0
    contact_kd: float = 20.0
    swing_kp: float = 400.0
    swing_kd: float = 40.0
    swing_rotation_kp: float = 300.0
    swing_rotation_kd: float = 35.0
    hand_pose_kp: float = 200.0
    hand_pose_kd: float = 28.0
    hand_pose_rotation_kp: float = 200.0
    hand_pose_rotation_kd: float = 28.0
    look_kp: float = 100.0
    look_kd: float = 20.0


@dataclass
class Limits:
    hand_max_force: float = 150.0
    foot_max_force: float = 2000.0
    joint_horizon: float = 0.1
    qdd_max: float = 1000.0


@dataclass
class Qp:
    eps_abs: float = 1e-5
    eps_rel: float = 1e-5
    max_iter: int = 4000
    polish: bool = False
    max_violation: float = 0.05


@dataclass
class Fallback:
    hold_ticks: int = 50
    kp: float = 300.0
    kd: float = 10.0


@dataclass
class ControllerConfig:
    control_rate: float = 1000.0
    settle_time: float = 1.0
    settle_wall_time: float = 5.0
    posture: str = "nominal_stance"
    friction: Friction = field(default_factory=Friction)
    dcm: Dcm = field(default_factory=Dcm)
    weights: Weights = field(default_factory=Weights)
    gains: Gains = field(default_factory=Gains)
    limits: Limits = field(default_factory=Limits)
    qp: Qp = field(default_factory=Qp)
    fallback: Fallback = field(default_factory=Fallback)

    # ------------------------------------------------------------------ dotted names
    def flat(self) -> dict[str, object]:
        """{'weights.contact': 1000.0, ...}: every parameter under its dotted ROS name."""
        out: dict[str, object] = {}

        def walk(obj, prefix):
            for f in fields(obj):
                val = getattr(obj, f.name)
                if is_dataclass(val):
                    walk(val, prefix + f.name + ".")
                else:
                    out[prefix + f.name] = val
        walk(self, "")
        return out

    def set(self, name: str, value) -> None:
        """Set one dotted parameter, converting to the field's type; ValueError if unknown/bad."""
        parts = name.split(".")
        obj = self
        for p in parts[:-1]:
            if not hasattr(obj, p) or not is_dataclass(getattr(obj, p)):
                raise ValueError(f"unknown momentum controller parameter {name!r}; known: {sorted(self.flat())}")
            obj = getattr(obj, p)
        leaf = parts[-1]
        kinds = {f.name: f.type for f in fields(obj)}
        if leaf not in kinds or is_dataclass(getattr(obj, leaf)):
            raise ValueError(f"unknown momentum controller parameter {name!r}; known: {sorted(self.flat())}")
        old = getattr(obj, leaf)
        try:
            if isinstance(old, bool):
                if not isinstance(value, bool):
                    raise TypeError
                new = value
            elif isinstance(old, int):
                new = int(value)
            elif isinstance(old, float):
                new = float(value)
            else:
                new = str(value)
        except (TypeError, ValueError):
            raise ValueError(f"parameter {name!r} needs a {type(old).__name__}, got {value!r}") from None
        if name.startswith("friction.") and not (0.0 <= new < 10.0):
            raise ValueError(f"parameter {name!r}: mu must be in [0, 10), got {new}")
        setattr(obj, leaf, new)

    @classmethod
    def from_flat(cls, values: dict[str, object]) -> "ControllerConfig":
        cfg = cls()
        for k, v in values.items():
            cfg.set(k, v)
        return cfg

    @classmethod
    def from_yaml(cls, path: str | Path | None = None, node: str = "momentum_controller") -> "ControllerConfig":
        """Load a ROS 2 parameter file (default config/momentum_controller.yaml)."""
        path = Path(path) if path is not None else paths.config("momentum_controller.yaml")
        with open(path) as fh:
            doc = yaml.safe_load(fh) or {}
        try:
            params = doc[node]["ros__parameters"]
        except (KeyError, TypeError):
            raise ValueError(f"{path}: expected '{node}: ros__parameters: ...'") from None
        flat: dict[str, object] = {}

        def walk(d, prefix):
            for k, v in d.items():
                if isinstance(v, dict):
                    walk(v, prefix + k + ".")
                else:
                    flat[prefix + k] = v
        walk(params, "")
        return cls.from_flat(flat)

    def copy(self) -> "ControllerConfig":
        return copy.deepcopy(self)

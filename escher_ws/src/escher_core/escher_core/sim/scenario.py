"""Scenario files: config/scenario_<name>.yaml (robot pose, box pose and size, friction, noise).

Layout (all SI units; see config/scenario_box.yaml for a commented example)::

    robot:
      base_xy: [x, y]            # m, pelvis position on the ground plane (height from the posture)
      base_yaw: 0.0              # rad
      initial_posture: nominal_stance   # a name in escher_core.model.postures.POSTURES
      hold_posture: nominal_stance      # joint-hold (stand-prep) target
      foot_ground_mu: 1.0        # foot sole / ground friction coefficient
    box:                         # optional; omit or null for no box
      size: [sx, sy, sz]         # m
      position: [x, y, z]        # m, box centre in the world
      yaw: 0.0                   # rad
      mu_s: 0.5                  # palm pad / box top, static
      mu_k: 0.4                  # palm pad / box top, kinetic (0 <= mu_k <= mu_s)
    sensors: realistic           # sensor profile, config/sensors_<name>.yaml (default ideal)
    noise:
      seed: 1                    # numpy Generator seed (also the sensor profile's and model error's)
      imu_accel_std: 0.0         # m/s^2, white noise per axis
      imu_gyro_std: 0.0          # rad/s
      imu_accel_bias: [0, 0, 0]  # m/s^2
      imu_gyro_bias: [0, 0, 0]   # rad/s
      ft_force_std: 0.0          # N
      ft_torque_std: 0.0         # N*m

`load_scenario(name_or_path)` returns a validated `Scenario`; a missing file, a YAML error or a bad
field raises ValueError naming the file and the field.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from escher_core import paths
from escher_core.model.postures import POSTURES


@dataclass(frozen=True)
class BoxSpec:
    size: tuple[float, float, float]
    position: tuple[float, float, float]
    yaw: float
    mu_s: float
    mu_k: float

    @property
    def top_height(self) -> float:
        """Height of the box top above the ground plane, m."""
        return self.position[2] + self.size[2] / 2.0


@dataclass(frozen=True)
class NoiseSpec:
    seed: int = 1
    imu_accel_std: float = 0.0
    imu_gyro_std: float = 0.0
    imu_accel_bias: tuple[float, float, float] = (0.0, 0.0, 0.0)
    imu_gyro_bias: tuple[float, float, float] = (0.0, 0.0, 0.0)
    ft_force_std: float = 0.0
    ft_torque_std: float = 0.0


@dataclass(frozen=True)
class Scenario:
    name: str
    base_xy: tuple[float, float] = (0.0, 0.0)
    base_yaw: float = 0.0
    initial_posture: str = "nominal_stance"
    hold_posture: str = "nominal_stance"
    foot_ground_mu: float = 1.0
    box: BoxSpec | None = None
    noise: NoiseSpec = field(default_factory=NoiseSpec)
    sensors: str = "ideal"       # sensor profile name (escher_core.sim.hardware)
    source: str = "<built in>"


def available_scenarios() -> list[str]:
    """Names of the scenario files in config/."""
    return sorted(p.stem[len("scenario_"):] for p in paths.config("").glob("scenario_*.yaml"))


class _Fields:
    """Reads fields of one YAML mapping, raising ValueError that names the file and field."""

    def __init__(self, source: str, prefix: str, data: object):
        self.source, self.prefix = source, prefix
        if not isinstance(data, dict):
            self.fail("", f"must be a mapping, got {type(data).__name__}")
        self.data = data

    def fail(self, key: str, why: str):
        name = f"{self.prefix}.{key}" if self.prefix and key else (self.prefix or key or "<top>")
        raise ValueError(f"{self.source}: field '{name}' {why}")

    def check_known(self, known: set[str]) -> None:
        extra = sorted(set(self.data) - known)
        if extra:
            self.fail(str(extra[0]), f"is not a known field (known: {sorted(known)})")

    def number(self, key, default=None, lo=-math.inf, hi=math.inf) -> float:
        v = self.data.get(key, default)
        if v is None or isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            self.fail(key, f"must be a finite number, got {v!r}")
        if not lo <= v <= hi:
            self.fail(key, f"must be in [{lo}, {hi}], got {v!r}")
        return float(v)

    def vector(self, key, n, default=None, positive=False) -> tuple[float, ...]:
        v = self.data.get(key, default)
        if (not isinstance(v, (list, tuple)) or len(v) != n
                or not all(isinstance(x, (int, float)) and not isinstance(x, bool)
                           and math.isfinite(x) for x in v)):
            self.fail(key, f"must be a list of {n} finite numbers, got {v!r}")
        if positive and min(v) <= 0:
            self.fail(key, f"must be all > 0, got {v!r}")
        return tuple(float(x) for x in v)

    def posture(self, key, default) -> str:
        v = self.data.get(key, default)
        if v not in POSTURES:
            self.fail(key, f"must be one of {sorted(POSTURES)}, got {v!r}")
        return v


def parse_scenario(data: object, name: str, source: str) -> Scenario:
    """A Scenario from the parsed YAML `data`; ValueError naming `source` and the field if invalid."""
    top = _Fields(source, "", data)
    top.check_known({"name", "robot", "box", "noise", "sensors"})
    from escher_core.sim.hardware.profile import available_profiles  # (it imports this module)
    sensors = data.get("sensors", "ideal")
    if sensors not in available_profiles():
        top.fail("sensors", f"must be one of {available_profiles()} (config/sensors_<name>.yaml), "
                            f"got {sensors!r}")
    robot = _Fields(source, "robot", data.get("robot", {}) or {})
    robot.check_known({"base_xy", "base_yaw", "initial_posture", "hold_posture", "foot_ground_mu"})
    box = None
    if data.get("box") is not None:
        b = _Fields(source, "box", data["box"])
        b.check_known({"size", "position", "yaw", "mu_s", "mu_k"})
        mu_s = b.number("mu_s", lo=0.0, hi=10.0)
        box = BoxSpec(size=b.vector("size", 3, positive=True), position=b.vector("position", 3),
                      yaw=b.number("yaw", 0.0), mu_s=mu_s, mu_k=b.number("mu_k", lo=0.0, hi=mu_s))
    n = _Fields(source, "noise", data.get("noise", {}) or {})
    n.check_known(set(NoiseSpec.__dataclass_fields__))
    seed = n.data.get("seed", 1)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        n.fail("seed", f"must be an integer >= 0, got {seed!r}")
    noise = NoiseSpec(
        seed=seed,
        imu_accel_std=n.number("imu_accel_std", 0.0, lo=0.0),
        imu_gyro_std=n.number("imu_gyro_std", 0.0, lo=0.0),
        imu_accel_bias=n.vector("imu_accel_bias", 3, (0.0, 0.0, 0.0)),
        imu_gyro_bias=n.vector("imu_gyro_bias", 3, (0.0, 0.0, 0.0)),
        ft_force_std=n.number("ft_force_std", 0.0, lo=0.0),
        ft_torque_std=n.number("ft_torque_std", 0.0, lo=0.0))
    return Scenario(
        name=str(data.get("name", name)),
        base_xy=robot.vector("base_xy", 2, (0.0, 0.0)),
        base_yaw=robot.number("base_yaw", 0.0),
        initial_posture=robot.posture("initial_posture", "nominal_stance"),
        hold_posture=robot.posture("hold_posture", "nominal_stance"),
        foot_ground_mu=robot.number("foot_ground_mu", 1.0, lo=0.0, hi=10.0),
        box=box, noise=noise, sensors=sensors, source=source)


def read_named_yaml(name_or_path: str | Path, prefix: str, what: str,
                    available: list[str]) -> tuple[str, Path, object]:
    """(name, path, parsed YAML) of config/<prefix><name>.yaml, or of a path to a .yaml file;
    ValueError for a missing file (naming `what` it should be, listing `available`) or a YAML error."""
    text = str(name_or_path)
    if text.endswith((".yaml", ".yml")) or "/" in text:
        path = Path(text)
        name = path.stem.removeprefix(prefix)
    else:
        name = text
        path = paths.config(f"{prefix}{name}.yaml")
    if not path.is_file():
        raise ValueError(f"unknown {what} {text!r}: no file {path}; available: {available}")
    try:
        return name, path, yaml.safe_load(path.read_text())
    except yaml.YAMLError as e:
        raise ValueError(f"{path}: not valid YAML: {e}") from None


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Load config/scenario_<name>.yaml (or a path to a .yaml file) and validate it."""
    name, path, data = read_named_yaml(name_or_path, "scenario_", "scenario", available_scenarios())
    return parse_scenario(data, name, str(path))

"""Sensor profiles: what the hardware stand-in publishes (config/sensors_<name>.yaml).

A profile has one optional section per sensor class; a section that is absent (or null) means
"as the simulator gives it" for that sensor: the ideal profile (config/sensors_ideal.yaml) has
no section at all and reproduces today's behaviour (the scenario's `noise:` section still applies);
the realistic profile (config/sensors_realistic.yaml) models every sensor of an ESCHER-class robot
and the model error. Layout (SI units; the YAML files justify each value from datasheets)::

    name: realistic
    encoders:        {bits: 18, noise_counts: 0.5, offset_std: 2.0e-4}       # -, counts, rad
    joint_velocity:  {cutoff_hz: 50.0}          # low-pass of the differentiated encoder, Hz
    effort:          {std: 0.5}                 # N m, white noise on the measured joint effort
    force_torque:    {offset_force_std: 2.0, offset_torque_std: 0.1,   # N, N m (start-up, per axis)
                      drift_force: 0.02, drift_torque: 0.001,          # N/sqrt(s), N m/sqrt(s)
                      noise_force_std: 0.25, noise_torque_std: 0.005}  # N, N m per sample
    imu:             {accel_noise_density: 1.0e-3, gyro_noise_density: 8.7e-5,  # per sqrt(Hz)
                      accel_bias_std: 0.02, gyro_bias_std: 7.0e-4,               # turn-on bias
                      accel_bias_walk: 4.0e-5, gyro_bias_walk: 4.0e-6,           # per sqrt(s)
                      filter_kp: 1.0, filter_ki: 0.3,   # the IMU's own Mahony filter, 1/s, 1/s^2
                      align_time: 1.0, align_kp: 10.0}  # its levelling at start-up, s, 1/s
    model_error:     {mass_std: 0.03, com_std: 0.005}  # relative, m (per link, per axis)

Noise densities become per-sample standard deviations as sigma_d = density / sqrt(dt), bias walks
as sigma_d = walk * sqrt(dt) (the discrete-time IMU model of Kalibr / Furgale et al. 2013).
`load_profile(name_or_path)` returns a validated SensorProfile; a missing file, a YAML error or a
bad field raises ValueError naming the file and the field, and nothing is built.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path

from escher_core import paths
from escher_core.sim.scenario import _Fields, read_named_yaml


@dataclass(frozen=True)
class EncoderSpec:
    bits: int = 18                # absolute encoder resolution: 2 pi / 2^bits rad per count
    noise_counts: float = 0.5     # white noise, std in counts
    offset_std: float = 0.0       # rad, per-joint zero offset drawn once (calibration error)

    @property
    def resolution(self) -> float:
        """One count, rad."""
        return 2.0 * math.pi / 2 ** self.bits


@dataclass(frozen=True)
class VelocitySpec:
    cutoff_hz: float = 50.0       # first-order low-pass of the backward difference, Hz


@dataclass(frozen=True)
class EffortSpec:
    std: float = 0.5              # N m, white noise per joint


@dataclass(frozen=True)
class ForceTorqueSpec:
    offset_force_std: float = 0.0     # N, per-axis offset drawn at start-up
    offset_torque_std: float = 0.0    # N m
    drift_force: float = 0.0          # N / sqrt(s), random walk of the offset
    drift_torque: float = 0.0         # N m / sqrt(s)
    noise_force_std: float = 0.0      # N, white noise per sample and axis
    noise_torque_std: float = 0.0     # N m


@dataclass(frozen=True)
class ImuSpec:
    accel_noise_density: float = 0.0  # m/s^2 / sqrt(Hz)
    gyro_noise_density: float = 0.0   # rad/s / sqrt(Hz)
    accel_bias_std: float = 0.0       # m/s^2, turn-on bias per axis
    gyro_bias_std: float = 0.0        # rad/s
    accel_bias_walk: float = 0.0      # m/s^2 / sqrt(s), bias random walk
    gyro_bias_walk: float = 0.0       # rad/s / sqrt(s)
    filter_kp: float = 1.0            # 1/s, Mahony proportional gain on the gravity error
    filter_ki: float = 0.3            # 1/s^2, Mahony integral gain (gyro bias)
    align_time: float = 1.0           # s, fast alignment after start-up (AHRS levelling)
    align_kp: float = 10.0            # 1/s, the proportional gain while aligning


@dataclass(frozen=True)
class ModelErrorSpec:
    mass_std: float = 0.0             # relative std of each link mass (inertia scaled with it)
    com_std: float = 0.0              # m, std of each link's CoM offset per axis

    def __post_init__(self):
        if not 0.0 <= self.mass_std < 0.25:
            raise ValueError(f"model_error.mass_std must be in [0, 0.25), got {self.mass_std}")


@dataclass(frozen=True)
class SensorProfile:
    name: str
    encoders: EncoderSpec | None = None
    joint_velocity: VelocitySpec | None = None
    effort: EffortSpec | None = None
    force_torque: ForceTorqueSpec | None = None
    imu: ImuSpec | None = None
    model_error: ModelErrorSpec | None = None
    source: str = "<built in>"

    @property
    def ideal(self) -> bool:
        """True when no sensor is modelled (the simulator's readings are passed through)."""
        return all(getattr(self, s) is None for s in _SECTIONS)


_SECTIONS = {"encoders": EncoderSpec, "joint_velocity": VelocitySpec, "effort": EffortSpec,
             "force_torque": ForceTorqueSpec, "imu": ImuSpec, "model_error": ModelErrorSpec}
IDEAL = SensorProfile("ideal")


def _section(source: str, key: str, data: object):
    """One section's spec from its mapping; every field a number >= 0 (bits an integer 8-32)."""
    spec = _SECTIONS[key]
    f = _Fields(source, key, data)
    f.check_known({fl.name for fl in fields(spec)})
    values = {}
    for fl in fields(spec):
        if fl.name not in f.data:
            continue
        if fl.name == "bits":
            bits = f.data["bits"]
            if not isinstance(bits, int) or isinstance(bits, bool) or not 8 <= bits <= 32:
                f.fail("bits", f"must be an integer in [8, 32], got {bits!r}")
            values["bits"] = bits
        else:
            values[fl.name] = f.number(fl.name, lo=0.0)
    try:
        return spec(**values)
    except ValueError as e:
        raise ValueError(f"{source}: {e}") from None


def parse_profile(data: object, name: str, source: str) -> SensorProfile:
    """A SensorProfile from parsed YAML; ValueError naming `source` and the field if invalid."""
    if data is None:
        data = {}
    top = _Fields(source, "", data)
    top.check_known({"name"} | set(_SECTIONS))
    sections = {k: _section(source, k, data[k]) for k in _SECTIONS if data.get(k) is not None}
    return SensorProfile(name=str(data.get("name", name)), source=source, **sections)


def available_profiles() -> list[str]:
    """Names of the profile files in config/ (sensors_<name>.yaml)."""
    return sorted(p.stem[len("sensors_"):] for p in paths.config("").glob("sensors_*.yaml"))


def load_profile(name_or_path: str | Path | SensorProfile) -> SensorProfile:
    """config/sensors_<name>.yaml (or a .yaml path), validated; a SensorProfile is returned as is."""
    if isinstance(name_or_path, SensorProfile):
        return name_or_path
    name, path, data = read_named_yaml(name_or_path, "sensors_", "sensor profile", available_profiles())
    return parse_profile(data, name, str(path))

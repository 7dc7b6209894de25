"""The hardware stand-in: what the robot's sensors report of the simulated world, per profile.

    world, hw, error = hardware_world("box", "realistic", seed=7)  # model error applied to the world
    world.step(tau)
    r = hw.read()            # once per sample: joints, ankle F/T, IMU as the hardware gives them
    r.joint_position, r.joint_velocity, r.joint_effort, r.ft["left"], r.imu

The world's true state is read here and nowhere else on the robot's side; `ideal` passes the
simulator's readings through (the scenario's `noise:` section applies to F/T and IMU, as before).
Each sensor draws from its own generator, spawned from one SeedSequence(seed), so adding a sensor
does not change another's noise.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from escher_core import paths
from escher_core.model.names import SIDES
from escher_core.sim.hardware.covariance import ImuCovariance, imu_covariance
from escher_core.sim.hardware.encoders import EffortSensors, JointEncoders
from escher_core.sim.hardware.force_torque import ForceTorqueErrors
from escher_core.sim.hardware.imu import ImuModel
from escher_core.sim.hardware.model_error import ModelError, perturbed_urdf
from escher_core.sim.hardware.profile import SensorProfile, load_profile
from escher_core.sim.sensors import ImuReading

_STREAMS = ("encoders", "effort", "ft_left", "ft_right", "imu")


@dataclass(frozen=True)
class HardwareReading:
    time: float                      # s, sim time of the sample
    joint_position: np.ndarray       # (38,) rad, world.joint_names order
    joint_velocity: np.ndarray       # (38,) rad/s
    joint_effort: np.ndarray         # (38,) N m
    ft: dict                         # side -> (force N, torque N m), {l,r}_ankle_ft frame
    imu: ImuReading                  # specific force, rate, the IMU's own orientation


class HardwareStandIn:
    """Sensors of `world` (an EscherWorld) under `profile`, sampled every `sample_period` s."""

    def __init__(self, world, profile: str | Path | SensorProfile = "realistic",
                 seed: int | None = None, sample_period: float | None = None):
        self.world = world
        self.profile = load_profile(profile)
        self.seed = int(world.scenario.noise.seed if seed is None else seed)
        self.dt = float(world.dt if sample_period is None else sample_period)
        if not self.dt >= world.dt * (1 - 1e-9):
            raise ValueError(f"sample_period must be >= the physics step {world.dt} s, got {self.dt}")
        rngs = dict(zip(_STREAMS, (np.random.default_rng(s)
                                   for s in np.random.SeedSequence(self.seed).spawn(len(_STREAMS)))))
        pr, n = self.profile, world.n_joints
        self.encoders = JointEncoders(pr.encoders, pr.joint_velocity, n, self.dt, rngs["encoders"])
        self.effort = EffortSensors(pr.effort, n, rngs["effort"])
        self.ft = ({s: ForceTorqueErrors(pr.force_torque, self.dt, rngs[f"ft_{s}"]) for s in SIDES}
                   if pr.force_torque is not None else None)
        self.imu = ImuModel(pr.imu, self.dt, rngs["imu"]) if pr.imu is not None else None
        self._last: HardwareReading | None = None

    def imu_covariance(self) -> ImuCovariance:
        """The covariances of the IMU readings this stand-in gives (hardware/covariance.py)."""
        return imu_covariance(self.profile, self.world.scenario.noise, self.dt)

    @property
    def imu_aligned_for(self) -> float | None:
        """s since the modelled IMU's filter levelled (None: not yet); 0.0 for the simulator's IMU
        (the ideal profile), whose orientation is the truth from the start."""
        return self.imu.aligned_for if self.imu is not None else 0.0

    def read(self) -> HardwareReading:
        """The sample at the world's current time (the same object if already read at this time).

        ValueError if the previous sample is not one sample period back (the filters need it)."""
        w = self.world
        if self._last is not None:
            if abs(w.time - self._last.time) < 0.5 * w.dt:
                return self._last
            if abs(w.time - self._last.time - self.dt) > 0.5 * w.dt:
                raise ValueError(f"hardware read at t = {w.time:.6f} s, {w.time - self._last.time:.6f} s "
                                 f"after the last one; it must be read every {self.dt} s")
        st = w.state()
        nj = w.n_joints
        q, qd = self.encoders.read(st.q[7:7 + nj], st.v[6:6 + nj])
        ideal_ft = self.ft is None
        ft = {}
        for s in SIDES:
            f, t = w.ankle_wrench(s, noisy=ideal_ft)
            ft[s] = (f, t) if ideal_ft else self.ft[s].read(f, t)
        imu = w.imu(noisy=True) if self.imu is None else self.imu.read(w.imu(noisy=False))
        self._last = HardwareReading(w.time, q, qd, self.effort.read(st.tau), ft, imu)
        return self._last


def hardware_world(scenario, profile: str | Path | SensorProfile | None = None, seed: int | None = None,
                   urdf: str | Path | None = None, sample_period: float | None = None, **world_kwargs):
    """(EscherWorld, HardwareStandIn, ModelError | None): the world simulating the robot with the
    profile's model error (a perturbed copy of `urdf`, default the nominal one) and its sensors,
    read every `sample_period` s (default every physics step). profile None: the scenario's
    `sensors`; seed None: the scenario's noise.seed. world_kwargs go to EscherWorld."""
    from escher_core.sim.scenario import Scenario, load_scenario
    from escher_core.sim.world import EscherWorld

    sc = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
    prof = load_profile(sc.sensors if profile is None else profile)
    seed = int(sc.noise.seed if seed is None else seed)
    nominal = Path(urdf) if urdf is not None else paths.robot_description("escher.urdf")
    error: ModelError | None = None
    if prof.model_error is not None:
        nominal, error = perturbed_urdf(nominal, prof.model_error, seed)
    world = EscherWorld(sc, urdf=nominal, **world_kwargs)
    return world, HardwareStandIn(world, prof, seed, sample_period), error

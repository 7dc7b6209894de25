"""The issue's figures for a sensor profile, offline: the controller on the estimated state.

    r = stand("realistic", seed=7, duration=60.0)   # StandResult: estimator errors, CoM drift
    p = push("realistic", seed=7)                   # 40 N for 0.1 s on the pelvis
    h = hand_force("realistic", seed=7)             # 15 N on the box top (right palm)
    w = walk("realistic", seed=7)                   # 2 m forward: the base estimate's error
    f = stale_imu("realistic", seed=7)              # the IMU frozen 2 s while standing (issue 18)

Each run builds the world with the profile's model error and sensors (hardware_world), lets the
estimator start in the joint hold, hands over to the MomentumController fed by RobotView, and
measures against the simulator's truth (world.state(), world.ground_truth()): evaluation only.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from escher_core import topics
from escher_core.control import MomentumController
from escher_core.control.sim_loop import ClosedLoop
from escher_core.faults import SensorFaults, check_fault
from escher_core.model import names
from escher_core.rotations import quat_to_matrix
from escher_core.sim.hardware import hardware_world
from escher_core.state.robot_view import RobotView

HOLD = 1.0          # s of joint hold before the handover (the graph's settle_time)
SAMPLE_EVERY = 10   # ticks between two error samples


@dataclass(frozen=True)
class StandResult:
    duration: float              # s of control after the handover
    position_drift: float        # m, |e(T) - e(0)| of the pelvis position error e = est - true
    position_error_max: float    # m, max |e(t)|
    tilt_error_max: float        # rad, max angle between the estimated and true pelvis z axes
    yaw_error_max: float         # rad, max |heading error|
    velocity_rms: float          # m/s, rms of |v_est - v_true| (pelvis frame)
    within_3_sigma: float        # fraction of samples whose position error is within 3 std per axis
    com_drift_30s: float         # m, max horizontal CoM excursion in the first 30 s (or duration)
    fallbacks: int


@dataclass(frozen=True)
class PushResult:
    peak: float                  # m, max horizontal CoM excursion after the push
    final: float                 # m, excursion 3 s after the push
    last_half_second_max: float  # m
    pelvis_height: float         # m, at the end
    fallbacks: int


@dataclass(frozen=True)
class WalkResult:
    distance: float              # m, true pelvis travel
    finished: bool
    fell: bool
    position_error_start: float  # m, |e| of the pelvis position estimate as the walk starts
    position_error_final: float  # m, |e| at the end (standing again)
    yaw_error_final: float       # rad, heading error at the end
    yaw_error_max: float         # rad, max |heading error| during the walk
    velocity_rms: float          # m/s, rms of |v_est - v_true| (pelvis frame) during the walk
    fallbacks: int


@dataclass(frozen=True)
class StaleImuResult:
    fault_duration: float        # s the IMU repeated its last reading
    position_error_max: float    # m, max |e| of the pelvis position estimate, fault and 1 s after
    tilt_error_max: float        # rad
    velocity_error_max: float    # m/s, max |v_est - v_true| (pelvis frame)
    pelvis_drop: float           # m, true pelvis height at the fault's start minus its minimum
    fallbacks: int


@dataclass(frozen=True)
class HandResult:
    normal_min: float            # N, true palm normal force, over 0.5 s after 1 s of settling
    normal_max: float
    normal_mean: float
    fallbacks: int


def _loop(scenario: str, profile, seed: int | None, posture: str | None = None,
          faults: SensorFaults | None = None):
    world, hw, _ = hardware_world(scenario, profile, seed)
    ctrl = MomentumController()
    if posture is not None:
        world.reset(posture)
        ctrl.set_posture_reference(posture)
    view = RobotView(hw if faults is None else FaultedSensors(hw, faults))
    loop = ClosedLoop(world, ctrl, hold_target=posture, observer=view)
    loop.hold(HOLD)
    loop.handover()
    return loop, view


class FaultedSensors:
    """The stand-in's readings through escher_core.faults (as the comms manager publishes them):
    a frozen IMU repeats its reading; a dropped one is held from the previous (the hold rule)."""

    def __init__(self, hardware, faults: SensorFaults):
        self.hardware, self.world, self.faults = hardware, hardware.world, faults
        self._imu = None

    def read(self):
        r = self.hardware.read()
        imu = r.imu
        values = self.faults.apply(topics.IMU, r.time, np.concatenate([imu.specific_force, imu.angular_velocity,
                                                                       imu.orientation]))
        if values is not None:
            self._imu = dataclasses.replace(imu, specific_force=values[0:3], angular_velocity=values[3:6],
                                            orientation=values[6:10])
        return dataclasses.replace(r, imu=self._imu if self._imu is not None else imu)


def base_errors(world, estimate) -> tuple[np.ndarray, float, float, np.ndarray]:
    """(position error m (3,), tilt error rad, yaw error rad, velocity error m/s (3,), pelvis
    frame) of a BaseEstimate against the world's true pelvis state."""
    st = world.state()
    Rt, Re = quat_to_matrix(st.q[3:7]), quat_to_matrix(estimate.orientation)
    tilt = float(np.arccos(np.clip(Rt[:, 2] @ Re[:, 2], -1.0, 1.0)))
    E = Rt.T @ Re
    yaw = float(np.arctan2(E[1, 0], E[0, 0]))
    return estimate.position - st.q[:3], tilt, yaw, estimate.linear_velocity - st.v[:3]


def stand(profile="realistic", seed: int | None = None, duration: float = 60.0,
          scenario: str = "standing") -> StandResult:
    """Stand `duration` s under the controller on the estimated state."""
    loop, view = _loop(scenario, profile, seed)
    world = loop.world
    c0 = loop.com()
    e0 = base_errors(world, view.estimate)[0]
    pos, tilt, yaw, vel, inside, com = [], [], [], [], [], []

    def on_tick(k, res):
        if k % SAMPLE_EVERY:
            return
        e = view.estimate
        dp, dt_, dy, dv = base_errors(world, e)
        pos.append(dp), tilt.append(dt_), yaw.append(dy), vel.append(dv)
        inside.append(bool(np.all(np.abs(dp) <= 3.0 * np.sqrt(np.diag(e.pose_covariance)[:3]))))
        if world.time - HOLD <= 30.0 + 1e-9:
            com.append(float(np.linalg.norm((loop.com() - c0)[:2])))
    loop.run(duration, on_tick=on_tick)
    pos, vel = np.array(pos), np.array(vel)
    return StandResult(duration, float(np.linalg.norm(pos[-1] - e0)),
                       float(np.linalg.norm(pos, axis=1).max()), float(max(tilt)),
                       float(np.max(np.abs(yaw))), float(np.sqrt((vel ** 2).sum(axis=1).mean())),
                       float(np.mean(inside)), float(max(com)), loop.fallbacks)


def push(profile="realistic", seed: int | None = None, force: float = 40.0,
         duration: float = 0.1) -> PushResult:
    """A lateral push of `force` N for `duration` s on the pelvis 0.3 s after the handover."""
    loop, _ = _loop("standing", profile, seed)
    c0 = loop.com()
    loop.run(0.3)
    loop.world.apply_wrench("pelvis", [0.0, force, 0.0], duration=duration)
    dev = []
    loop.run(3.0, on_tick=lambda k, r: dev.append(float(np.linalg.norm((loop.com() - c0)[:2]))))
    return PushResult(max(dev), dev[-1], max(dev[-500:]), float(loop.world.state().q[2]), loop.fallbacks)


def hand_force(profile="realistic", seed: int | None = None, normal: float = 15.0) -> HandResult:
    """The right palm on the box top (HAND_ON_BOX), loaded over 1 s, then `normal` N requested;
    the true normal force over 0.5 s after 1 s of settling."""
    loop, _ = _loop("box", profile, seed, posture="hand_on_box")
    ctrl, world = loop.ctrl, loop.world
    if not world.ground_truth().palms["right"].in_contact:
        raise RuntimeError("the right palm is not on the box after the joint hold")
    loop.run(0.2)
    loop.run(1.0, before_tick=lambda k: ctrl.set_contact_weights({"right_hand": (k + 1) / 1000.0}))
    ctrl.set_hand_wrench(names.hand("right"), [0.0, 0.0, normal])
    fn = []
    loop.run(1.5, on_tick=lambda k, r: fn.append(world.ground_truth().palms["right"].force[2])
             if k >= 1000 else None)
    return HandResult(float(min(fn)), float(max(fn)), float(np.mean(fn)), loop.fallbacks)


def walk(profile="realistic", seed: int | None = None, stand_first: float = 0.3) -> WalkResult:
    """Walk to GOALS["forward"] (2 m) after `stand_first` s of standing, the controller and its
    walker on the estimated state; the footsteps are planned from the true stance (the planning
    is not what this measures). The base estimate's error against the truth, every tick."""
    from escher_core.locomotion.acceptance import GOALS
    from escher_core.locomotion.closed_loop import WalkingLoop

    loop, view = _loop("standing", profile, seed)
    loop.run(stand_first)
    world, wl = loop.world, WalkingLoop(loop)
    e0 = float(np.linalg.norm(base_errors(world, view.sample())[0]))
    yaw, vel = [], []

    def before_tick(k, cmd):
        _, _, dy, dv = base_errors(world, view.sample())
        yaw.append(dy), vel.append(dv)
    log = wl.walk(wl.plan_to(GOALS["forward"]), before_tick=before_tick)
    dp, _, dy, _ = base_errors(world, view.sample())
    r = log.report()
    return WalkResult(r.distance_m, r.finished, r.fell, e0, float(np.linalg.norm(dp)), dy,
                      float(np.max(np.abs(yaw))), float(np.sqrt((np.array(vel) ** 2).sum(axis=1).mean())),
                      loop.fallbacks)


def stale_imu(profile="realistic", seed: int | None = None, duration: float = 2.0, kind: str = "frozen") -> StaleImuResult:
    """Standing on the estimate, the IMU `kind` (frozen: its last reading repeated; silent: held
    from its last message) for `duration` s from 0.3 s after the handover; the base estimate's
    errors over the fault and 1 s after it, and the true pelvis drop."""
    faults = SensorFaults()
    loop, view = _loop("standing", profile, seed, faults=faults)
    world = loop.world
    start = world.time + 0.3
    faults.add(check_fault(kind, topics.IMU, start, duration))
    loop.run(0.3)
    z0 = float(world.state().q[2])
    pos, tilt, vel, z = [], [], [], []

    def on_tick(k, res):
        dp, dt_, _, dv = base_errors(world, view.estimate)
        pos.append(float(np.linalg.norm(dp))), tilt.append(dt_), vel.append(float(np.linalg.norm(dv)))
        z.append(float(world.state().q[2]))
    loop.run(duration + 1.0, on_tick=on_tick)
    return StaleImuResult(duration, max(pos), max(tilt), max(vel), z0 - min(z), loop.fallbacks)

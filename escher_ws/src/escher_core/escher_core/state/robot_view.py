"""The robot's own view of its state, offline: the hardware stand-in's sensors through the
BaseStateEstimator, as (q, v, t) for the controller (what the graph does with the comms manager,
the state_estimator node and the controller, without ROS).

    world, hw, _ = hardware_world("standing", "realistic")
    view = RobotView(hw, BaseStateEstimator(initial_xy=world.scenario.base_xy,
                                            initial_yaw=world.scenario.base_yaw))
    loop = ClosedLoop(world, MomentumController(), observer=view)
"""
from __future__ import annotations

import numpy as np

from escher_core.state.estimator import BaseEstimate, BaseStateEstimator
from escher_core.state.imu_watch import ImuWatch


class RobotView:
    """`hardware`: the stand-in (escher_core.sim.hardware.HardwareStandIn: read() once per sample,
    and its world's joint names and scenario start pose)."""

    def __init__(self, hardware, estimator: BaseStateEstimator | None = None):
        self.hardware = hardware
        self.estimator = estimator if estimator is not None else BaseStateEstimator(
            initial_xy=hardware.world.scenario.base_xy, initial_yaw=hardware.world.scenario.base_yaw)
        if tuple(hardware.world.joint_names) != tuple(self.estimator.kin.model.joint_names):
            raise ValueError("hardware and estimator model disagree on the joint order")
        self.contact_set = None          # the motion manager's contact names, when there is one
        self.imu_watch = ImuWatch(self.estimator.config.stale_after)   # as the state_estimator node
        self.estimate: BaseEstimate | None = None
        self.reading = None
        self._time: float | None = None

    def sample(self) -> BaseEstimate | None:
        """Read the sensors at the world's current sample and estimate (once per sample)."""
        r = self.hardware.read()
        if self._time != r.time:
            self._time = r.time
            self.reading = r
            fz = {side: float(r.ft[side][0][2]) for side in r.ft}
            f, w = r.imu.specific_force, r.imu.angular_velocity
            stale = self.imu_watch.stale(r.time, f, w) and self.estimator.started
            self.estimate = self.estimator.step(r.time, f, w, r.joint_position, fz, self.contact_set,
                                                joint_velocities=r.joint_velocity, imu_stale=stale)
        return self.estimate

    def observe(self) -> tuple[np.ndarray, np.ndarray, float]:
        """(q, v, t) at the world's current sample (Pinocchio convention, joints as measured).

        RuntimeError while the estimator has not started (before both feet carry the robot)."""
        self.sample()
        r = self.reading
        if self.estimate is None:
            raise RuntimeError(f"t = {r.time:.3f} s: the base estimate has not started (the robot is "
                               "not standing still on both feet yet)")
        e = self.estimate
        return (np.concatenate([e.q_base, r.joint_position]),
                np.concatenate([e.v_base, r.joint_velocity]), r.time)

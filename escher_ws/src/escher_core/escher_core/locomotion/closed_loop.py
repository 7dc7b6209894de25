"""Walking in the pure-Python closed loop (EscherWorld + MomentumController, no ROS).

    wl = standing_walking_loop(world)     # world: an EscherWorld("standing") (from the hardware side)
    log = wl.walk(wl.plan_to(Pose2D(2.0, 0.0, 0.0)))
    print(log.report())

The walk runs through the controller node's own WalkRunner (runner.py); it reads what the robot
senses: the ankle F/T normal forces and the sole poses from the controller's kinematics (never the
simulator's ground truth).
"""
from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

from escher_core.locomotion.footsteps import (Footstep, Pose2D, Stance, StepLimits, steps_from_stance_frame,
                                              validate_footsteps)
from escher_core.locomotion.gait import GaitParams
from escher_core.locomotion.planner import plan_footsteps
from escher_core.locomotion.report import FALL_HEIGHT, WalkReport, walk_report
from escher_core.locomotion.runner import WalkRequest, WalkRunner, WalkState, stance_from_model
from escher_core.locomotion.walker import GaitCommand, TouchdownParams
from escher_core.model.names import SIDES
from escher_core.rotations import quat_to_matrix, yaw_of


@dataclass
class WalkLog:
    t: list = field(default_factory=list)
    phase: list = field(default_factory=list)
    com: list = field(default_factory=list)
    dcm: list = field(default_factory=list)
    dcm_ref: list = field(default_factory=list)
    vrp: list = field(default_factory=list)
    solve_time: list = field(default_factory=list)     # s, the controller's tick (update + build + solve)
    events: list = field(default_factory=list)
    fallbacks: int = 0
    start_frame: Pose2D | None = None
    goal_frame: Pose2D | None = None
    start_pelvis: Pose2D | None = None
    end_pelvis: Pose2D | None = None
    steps: int = 0
    duration: float = 0.0          # s, start of the walk -> at rest (robot time)
    finished: bool = False
    min_pelvis_height: float = float("inf")
    wall_time: float = 0.0

    def report(self) -> WalkReport:
        return walk_report(self.start_frame, self.start_pelvis, self.goal_frame, self.end_pelvis,
                           self.steps, self.duration, self.finished, self.min_pelvis_height, self.wall_time)


def pelvis_pose(q) -> Pose2D:
    """Planar pose of the pelvis from a configuration q (x, y and the heading of its x axis)."""
    return Pose2D(float(q[0]), float(q[1]), yaw_of(quat_to_matrix(q[3:7])))


def standing_walking_loop(world, limits: StepLimits | None = None, gait: GaitParams | None = None,
                          settle: float = 0.3) -> "WalkingLoop":
    """A fresh world (an EscherWorld at 1 kHz, which the caller takes from the hardware side:
    escher_comms.hardware, or escher_core.sim in tests) with a new controller in charge after a
    joint hold, standing."""
    from escher_core.control import MomentumController
    from escher_core.control.sim_loop import ClosedLoop

    loop = ClosedLoop(world, MomentumController())
    loop.hold(0.3)
    loop.handover()
    loop.run(settle)
    return WalkingLoop(loop, limits, gait)


class WalkingLoop:
    def __init__(self, loop, limits: StepLimits | None = None, gait: GaitParams | None = None,
                 touchdown: TouchdownParams | None = None):
        self.loop, self.ctrl, self.world = loop, loop.ctrl, loop.world
        self.limits = limits or StepLimits()
        self.gait = gait or GaitParams()
        self.touchdown = touchdown or TouchdownParams()

    def stance(self) -> Stance:
        st = self.world.state()
        self.ctrl.model.update_kinematics(st.q, st.v)
        return stance_from_model(self.ctrl.model)

    def plan_to(self, goal: Pose2D) -> list[Footstep]:
        return plan_footsteps(goal, self.stance(), self.limits)

    def footsteps(self, items) -> list[Footstep]:
        """(side, x, y, yaw) in the stance frame -> validated world footsteps."""
        stance = self.stance()
        return validate_footsteps(steps_from_stance_frame(items, stance), stance, self.limits)

    def foot_forces(self) -> dict:
        """The ankle F/T normal forces (N, + when the ground pushes the foot up), by side."""
        return {side: float(self.world.ankle_wrench(side)[0][2]) for side in SIDES}

    def walk(self, steps: list[Footstep], settle: float = 1.0,
             before_tick: Callable[[int, GaitCommand], None] | None = None) -> WalkLog:
        """Walk `steps` from the current stance (the controller's WalkRunner, as in the node), then
        stand `settle` s; returns the log."""
        stance = self.stance()
        t0 = self.world.time
        runner = WalkRunner(self.gait, self.touchdown, self.limits)
        self.runner = runner
        runner.request(WalkRequest(1, tuple(steps), t0))
        log = WalkLog(start_frame=stance.frame, start_pelvis=pelvis_pose(self.world.state().q), steps=len(steps))
        wall0 = time.perf_counter()
        k, done_at = 0, None
        while True:
            t = self.world.time
            status = runner.tick(self.ctrl, t, self.foot_forces())
            if status.state == WalkState.FAILED:
                raise RuntimeError(status.message)
            cmd = runner.last_command
            if k == 0:
                self.plan, self.walker = runner.plan, runner.walker
                log.goal_frame = runner.plan.final_stance.frame
            if before_tick is not None:
                before_tick(k, cmd)
            res = self.loop.tick()
            log.t.append(t)
            log.phase.append(cmd.phase)
            log.com.append(res.com)
            log.dcm.append(res.dcm)
            log.dcm_ref.append(res.dcm_ref)
            log.vrp.append(res.vrp)
            log.solve_time.append(res.solve_time)
            if done_at is None:
                log.events.extend((t,) + e for e in cmd.events)
            log.fallbacks += int(res.fallback)
            k += 1
            if status.state == WalkState.DONE and done_at is None:
                done_at = t
                log.duration, log.finished = t - t0, True
            if done_at is not None and t - done_at >= settle:
                break
            z = self.world.state().q[2]
            log.min_pelvis_height = min(log.min_pelvis_height, z)
            if z < FALL_HEIGHT:                           # fell: stop
                runner.abort(self.ctrl, "fell")
                break
        log.wall_time = time.perf_counter() - wall0
        log.end_pelvis = pelvis_pose(self.world.state().q)
        return log

"""Walking in the pure-Python closed loop (EscherWorld + MomentumController, no ROS).

    wl = standing_walking_loop(world)     # world: an EscherWorld("standing") (from the hardware side)
    log = wl.walk(wl.plan_to(Pose2D(2.0, 0.0, 0.0)))
    print(log.report())

The walker reads what the robot senses: the ankle F/T normal forces and the sole heights from the
controller's kinematics (never the simulator's ground truth).
"""
from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

from escher_core.locomotion.footsteps import (Footstep, Pose2D, Stance, StepLimits, steps_from_stance_frame,
                                              validate_footsteps)
from escher_core.locomotion.gait import GaitParams, WalkPlan
from escher_core.locomotion.planner import plan_footsteps
from escher_core.locomotion.report import FALL_HEIGHT, WalkReport, walk_report
from escher_core.locomotion.walker import FootSensing, GaitCommand, TouchdownParams, Walker
from escher_core.model.names import FEET, SIDES, foot
from escher_core.rotations import quat_to_matrix, yaw_of


def stance_from_model(model) -> Stance:
    """The soles' placements (world) at the model's last update."""
    feet = {}
    for side in SIDES:
        p, R = model.contact_pose[foot(side)]
        feet[side] = Footstep(side, float(p[0]), float(p[1]), yaw_of(R), float(p[2]))
    return Stance(feet)


def apply_command(ctrl, cmd: GaitCommand) -> None:
    """Hand one gait command to the controller: contact weights, swing targets, pelvis heading."""
    ctrl.set_contact_weights(cmd.contact_weights)
    for f in FEET:
        ctrl.set_swing_target(f, cmd.swing.get(f))
    ctrl.set_pelvis_yaw(cmd.pelvis_yaw)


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

    def sense(self) -> FootSensing:
        m = self.ctrl.model
        forces, heights, poses = {}, {}, {}
        for side in SIDES:
            forces[side] = float(self.world.ankle_wrench(side)[0][2])
            pos, R = m.contact_pose[foot(side)]
            heights[side] = float(pos[2])
            poses[side] = (float(pos[0]), float(pos[1]), float(pos[2]), yaw_of(R))
        return FootSensing(forces, heights, poses)

    def walk(self, steps: list[Footstep], settle: float = 1.0,
             before_tick: Callable[[int, GaitCommand], None] | None = None) -> WalkLog:
        """Walk `steps` from the current stance, then stand `settle` s; returns the log."""
        stance = self.stance()
        com0 = self.ctrl.model.com.copy()
        plan = WalkPlan.build(steps, stance, com0, self.limits, self.gait)
        t0 = self.world.time
        walker = Walker(plan, t0, self.touchdown)
        self.plan, self.walker = plan, walker
        self.ctrl.set_dcm_plan(walker.dcm, t0)
        log = WalkLog(start_frame=stance.frame, goal_frame=plan.final_stance.frame,
                      start_pelvis=pelvis_pose(self.world.state().q), steps=len(steps))
        wall0 = time.perf_counter()
        k, done_at = 0, None
        while True:
            t = self.world.time
            cmd = walker.update(t, self.sense())
            self.ctrl.set_dcm_plan(walker.dcm, t)
            apply_command(self.ctrl, cmd)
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
            log.events.extend((t,) + e for e in cmd.events)
            log.fallbacks += int(res.fallback)
            k += 1
            if cmd.done and done_at is None:
                done_at = t
                log.duration, log.finished = t - t0, True
            if done_at is not None and t - done_at >= settle:
                break
            z = self.world.state().q[2]
            log.min_pelvis_height = min(log.min_pelvis_height, z)
            if z < FALL_HEIGHT:                           # fell: stop
                break
        log.wall_time = time.perf_counter() - wall0
        log.end_pelvis = pelvis_pose(self.world.state().q)
        for f in FEET:
            self.ctrl.set_swing_target(f, None)
        self.ctrl.set_dcm_plan(None, self.world.time)
        return log

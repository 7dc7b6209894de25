"""A walk as the controller runs it, tick by tick (the momentum controller node and the pure-Python
closed loop share this): a requested footstep list starts at a given sim time, then every tick the
Walker's contact weights, swing targets, heading and DCM plan go to the controller before its QP.

    runner = WalkRunner()
    runner.request(WalkRequest(plan_id=3, steps=steps, start_time=12.5))   # world footsteps
    status = runner.tick(ctrl, t, normal_force={"left": 380.0, "right": 2.0})
    res = ctrl.step(q, v, t)

The stance and the CoM the plan starts from are the controller model's at its last update (the
previous tick); the feet are sensed from the ankle F/T normal forces given (N) and the sole poses
of that model (kinematics). Determinism: in lockstep a walk starts on the first tick at or after
its start_time, so the same request gives the same walk. Times s, lengths m, angles rad, world.
"""
from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from escher_core.locomotion.footsteps import Footstep, Stance, StepLimits
from escher_core.locomotion.gait import GaitParams, WalkPlan
from escher_core.locomotion.walker import (DOUBLE_SUPPORT, STANDING, STOPPING, FootSensing, GaitCommand,
                                           TouchdownParams, Walker)
from escher_core.model.names import FEET, SIDES, foot
from escher_core.rotations import yaw_of


class WalkState(enum.IntEnum):
    """The values of the constants of escher_interfaces/msg/WalkStatus.msg."""

    IDLE = 0          # no walk requested yet
    WAITING = 1       # requested, waiting for its start time
    WALKING = 2
    DONE = 3          # every step landed and the DCM came to rest over the final stance
    FAILED = 4        # not started or given up (the message says why)


@dataclass(frozen=True)
class WalkRequest:
    """A footstep list to walk: sole frame placements in the world (z is taken from the stance:
    flat ground), their timings (None: StepLimits defaults), from the first tick >= start_time (s)."""

    plan_id: int
    steps: tuple
    start_time: float


@dataclass(frozen=True)
class WalkStatus:
    plan_id: int
    state: WalkState
    phase: str                  # walker.GAIT_PHASES
    steps_done: int
    steps_planned: int
    message: str = ""
    t_start: float = math.nan   # s, the tick the walk started on


def stance_from_model(model) -> Stance:
    """The soles' placements (world) at the model's last update."""
    feet = {}
    for side in SIDES:
        p, R = model.contact_pose[foot(side)]
        feet[side] = Footstep(side, float(p[0]), float(p[1]), yaw_of(R), float(p[2]))
    return Stance(feet)


def sense_feet(model, normal_force: dict | None) -> FootSensing:
    """FootSensing from ankle F/T normal forces {side: N} and the sole frames of `model`."""
    heights, poses = {}, {}
    for side in SIDES:
        pos, R = model.contact_pose[foot(side)]
        heights[side] = float(pos[2])
        poses[side] = (float(pos[0]), float(pos[1]), float(pos[2]), yaw_of(R))
    return FootSensing(dict(normal_force or {}), heights, poses)


def apply_command(ctrl, cmd: GaitCommand) -> None:
    """Hand one gait command to the controller: contact weights, swing targets, pelvis heading."""
    ctrl.set_contact_weights(cmd.contact_weights)
    for f in FEET:
        ctrl.set_swing_target(f, cmd.swing.get(f))
    ctrl.set_pelvis_yaw(cmd.pelvis_yaw)


class WalkRunner:
    def __init__(self, gait: GaitParams | None = None, touchdown: TouchdownParams | None = None,
                 limits: StepLimits | None = None):
        self.gait = gait or GaitParams()
        self.touchdown = touchdown or TouchdownParams()
        self.limits = limits or StepLimits()        # only its default timings are used here
        self.plan: WalkPlan | None = None
        self.walker: Walker | None = None
        self.last_command: GaitCommand | None = None
        self._pending: WalkRequest | None = None
        self.status = WalkStatus(0, WalkState.IDLE, STANDING, 0, 0, "no walk requested")

    @property
    def walking(self) -> bool:
        return self.walker is not None

    @property
    def pending(self) -> WalkRequest | None:
        """The requested walk waiting for its start time."""
        return self._pending

    def request(self, req: WalkRequest) -> WalkStatus:
        """Take a walk to start at req.start_time; refused (FAILED) while another one runs."""
        if self.walking:
            return WalkStatus(req.plan_id, WalkState.FAILED, self.status.phase, 0, len(req.steps),
                              f"plan {req.plan_id} refused: plan {self.status.plan_id} is being walked")
        if not req.steps or not all(isinstance(s, Footstep) for s in req.steps):
            self.status = WalkStatus(req.plan_id, WalkState.FAILED, STANDING, 0, len(req.steps),
                                     "a walk needs at least one footstep")
            return self.status
        self._pending = req
        self.status = WalkStatus(req.plan_id, WalkState.WAITING, STANDING, 0, len(req.steps),
                                 f"starts at t = {req.start_time:.3f} s")
        return self.status

    def abort(self, ctrl, why: str) -> WalkStatus:
        """Give up the pending or running walk (e.g. the controller left control)."""
        if self._pending is None and not self.walking:
            return self.status
        s = self.status
        self._pending, self.walker = None, None
        for f in FEET:
            ctrl.set_swing_target(f, None)
        self.status = WalkStatus(s.plan_id, WalkState.FAILED, STANDING, s.steps_done, s.steps_planned,
                                 f"walk aborted after {s.steps_done} of {s.steps_planned} steps: {why}",
                                 s.t_start)
        return self.status

    def controller_inactive(self, ctrl, taking_over: bool) -> WalkStatus:
        """The controller is not balancing at this tick. A walk not started yet waits while the
        controller is `taking_over` in this tick (it starts at the next one); otherwise the pending
        or running walk is aborted."""
        if taking_over and not self.walking:
            return self.status
        return self.abort(ctrl, "the controller is not balancing (joint hold)")

    def tick(self, ctrl, t: float, normal_force: dict | None = None) -> WalkStatus:
        """Before the controller's step at sim time t (s): start a due walk, advance a running one."""
        if self._pending is not None and t + 1e-9 >= self._pending.start_time:
            self._start(ctrl, t, self._pending)
        if not self.walking:
            return self.status
        cmd = self.walker.update(t, sense_feet(ctrl.model, normal_force))
        self.last_command = cmd
        ctrl.set_dcm_plan(self.walker.dcm, t)
        apply_command(ctrl, cmd)
        s = self.status
        if cmd.done:
            self.walker = None       # the DCM plan stays the reference: it holds its final CoM
            self.status = WalkStatus(s.plan_id, WalkState.DONE, STANDING, cmd.steps_done, cmd.steps_planned,
                                     f"{cmd.steps_done} steps walked in {t - s.t_start:.2f} s", s.t_start)
        else:
            phase = STOPPING if cmd.steps_done == cmd.steps_planned else cmd.phase
            self.status = WalkStatus(s.plan_id, WalkState.WALKING, phase, cmd.steps_done, cmd.steps_planned,
                                     s.message, s.t_start)
        return self.status

    def _start(self, ctrl, t: float, req: WalkRequest) -> None:
        self._pending = None
        if not ctrl.active:
            self.status = WalkStatus(req.plan_id, WalkState.FAILED, STANDING, 0, len(req.steps),
                                     "the controller is not balancing (joint hold): walk not started")
            return
        stance = stance_from_model(ctrl.model)
        steps = [Footstep(s.side, s.x, s.y, s.yaw, stance.z, s.single_support, s.double_support)
                 for s in req.steps]
        try:
            plan = WalkPlan.build(steps, stance, ctrl.model.com.copy(), self.limits, self.gait)
        except ValueError as err:
            self.status = WalkStatus(req.plan_id, WalkState.FAILED, STANDING, 0, len(steps), f"no walk: {err}")
            return
        self.plan, self.walker = plan, Walker(plan, t, self.touchdown)
        late = t - req.start_time
        self.status = WalkStatus(req.plan_id, WalkState.WALKING, DOUBLE_SUPPORT, 0, len(steps),
                                 f"started at t = {t:.3f} s" + (f" ({late:.3f} s late)" if late > 2e-3 else ""), t)


"""The locomotion machine's walking and stepping (thesis 3.2.1, Table 3.1 Walk, Step and their
_manipulate variants).

A walk_to goal (a pose of the stance frame) or an explicit footstep list (in the stance frame) is
checked against the step limits and planned here into world footsteps; the accepted plan goes to
the momentum controller (the node publishes it as a FootstepPlan), which runs it tick by tick
(escher_core.locomotion.runner) and reports a WalkStatus; from that the supervisor knows the gait
phase (standing, double support, single support left/right, stopping) and the steps done / planned,
and when the walk is done or failed. Times s of sim time, lengths m, angles rad, world frame.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import ClassVar

from escher_core.locomotion.footsteps import (Footstep, Pose2D, Stance, StepLimits, steps_from_stance_frame,
                                              validate_footsteps)
from escher_core.locomotion.gait import GaitParams, step_timings
from escher_core.locomotion.planner import GOAL_TOLERANCE, plan_footsteps
from escher_core.locomotion.runner import WalkState, WalkStatus
from escher_core.locomotion.walker import STANDING
from escher_core.model.names import SIDES
from escher_core.motion.behavior import STEPPING, WALKING
from escher_core.motion.codes import MotionCode, MotionEvent, Reply
from escher_core.params import FromParameters


@dataclass(frozen=True)
class WalkingConfig(FromParameters):
    """The step limits and walk timing: parameters of config/motion_manager.yaml."""

    NODE: ClassVar[str] = "motion_manager"

    max_step_length: float
    max_step_backward: float
    step_width: float
    min_step_width: float
    max_step_width: float
    max_step_turn: float
    single_support: float
    double_support: float
    max_steps: int
    walk_start_delay: float
    walk_ack_timeout: float

    def __post_init__(self) -> None:
        super().__post_init__()
        self.limits()           # the rules between them (min_step_width <= step_width <= max_step_width)

    def limits(self, step_length: float = 0.0, single_support: float = 0.0) -> StepLimits:
        """StepLimits of these parameters; step_length / single_support > 0 override the defaults
        (ValueError when they break a limit)."""
        if step_length > self.max_step_length + 1e-12:
            raise ValueError(f"step_length {step_length:.3f} m exceeds max_step_length {self.max_step_length:.3f} m")
        return StepLimits(max_length=step_length or self.max_step_length, max_backward=self.max_step_backward,
                          width=self.step_width, min_width=self.min_step_width, max_width=self.max_step_width,
                          max_turn=self.max_step_turn, single_support=single_support or self.single_support,
                          double_support=self.double_support, max_steps=self.max_steps)


@dataclass(frozen=True)
class PlannedWalk:
    """An accepted walk: world footsteps from start_time (s)."""

    plan_id: int
    start_time: float
    steps: tuple
    duration: float           # s, planned: start to the DCM at rest


@dataclass(frozen=True)
class WalkAnswer:
    """The answer to walk_to / footsteps: the Reply and, when accepted, the plan's id, steps, duration."""

    reply: Reply
    plan_id: int = 0
    steps: int = 0
    duration: float = 0.0


@dataclass(frozen=True)
class WalkContext:
    """What a walk request is checked against: the behavior, the time (s), the stable-stand check
    (code, why) and whether the sole poses are fresh."""

    behavior: str
    t: float
    stable: tuple
    stance_fresh: bool


def timed(steps, limits: StepLimits) -> list:
    """The steps with every timing explicit (the limits' defaults where a step has none), so the
    controller walks them exactly as planned here."""
    return [replace(s, single_support=s.single_support or limits.single_support,
                    double_support=s.double_support or limits.double_support) for s in steps]


def _finite(*values) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in values)


class WalkSupervisor:
    def __init__(self, config: WalkingConfig, gait: GaitParams | None = None):
        self.config = config
        self.gait = gait or GaitParams()
        self.stance: Stance | None = None
        self.stance_t: float | None = None
        self.plan: PlannedWalk | None = None        # the last accepted walk
        self.running = False                         # accepted and neither done nor failed
        self.phase = STANDING
        self.steps_done = 0
        self._next_id = 1
        self._status: WalkStatus | None = None

    @property
    def plan_id(self) -> int:
        return self.plan.plan_id if self.plan else 0

    @property
    def steps_planned(self) -> int:
        return len(self.plan.steps) if self.plan else 0

    def ingest(self, t: float, sole_poses: dict | None, status: WalkStatus | None) -> None:
        """The soles' poses {side: (x, y, z, yaw)} from kinematics and the controller's last WalkStatus."""
        if sole_poses and all(s in sole_poses and _finite(*sole_poses[s]) for s in SIDES):
            self.stance = Stance({s: Footstep(s, *(float(v) for v in (sole_poses[s][0], sole_poses[s][1],
                                                                      sole_poses[s][3], sole_poses[s][2])))
                                  for s in SIDES})
            self.stance_t = t
        if status is not None:
            self._status = status

    # ------------------------------------------------------------------ requests
    def _refusal(self, ctx: WalkContext, kinds: frozenset, what: str) -> Reply | None:
        """Why a walk_to / footsteps request cannot be taken now (None: it can)."""
        b = ctx.behavior
        if b not in kinds:
            why = ("walking is refused in multi_contact: a hand is loaded (deload it first: set_behavior "
                   "stand_manipulate)" if b == "multi_contact" else f"{what} is taken in {' or '.join(sorted(kinds))}")
            return Reply.refused(MotionCode.WRONG_BEHAVIOR, f"{what} refused: {why}; current behavior is {b}")
        if self.running:
            return Reply.refused(MotionCode.WALKING, f"{what} refused: plan {self.plan_id} is being walked "
                                                     f"({self.steps_done} of {self.steps_planned} steps)")
        code, why = ctx.stable
        if code == MotionCode.OK and not ctx.stance_fresh:
            code, why = MotionCode.NO_STATE_ESTIMATE, "no sole poses (kinematics) newer than the state timeout"
        return None if code == MotionCode.OK else Reply.refused(code, f"{what} refused: {why}")

    def walk_to(self, ctx: WalkContext, x, y, yaw, step_length=0.0, step_duration=0.0) -> WalkAnswer:
        """The walk_to service (Walk, Walk Manipulate): checked, planned, started; or refused."""
        refused = self._refusal(ctx, WALKING, "walk_to")
        if refused:
            return WalkAnswer(refused)
        answer, steps = self.plan_walk_to(x, y, yaw, step_length, step_duration)
        if not answer.reply.success:
            return answer
        return self.start(steps, ctx.t, f"walking to ({x:.3f} m, {y:.3f} m, {math.degrees(yaw):.1f} deg)")

    def footsteps(self, ctx: WalkContext, items) -> WalkAnswer:
        """The footsteps service (Step, Step Manipulate): checked, started; or refused."""
        refused = self._refusal(ctx, STEPPING, "footsteps")
        if refused:
            return WalkAnswer(refused)
        answer, steps = self.plan_footsteps(items)
        return self.start(steps, ctx.t, "stepping") if answer.reply.success else answer

    def plan_walk_to(self, x, y, yaw, step_length=0.0, step_duration=0.0) -> tuple[WalkAnswer, list]:
        """Footsteps (world) to a goal of the stance frame; (answer, steps). Changes nothing."""
        if not _finite(x, y, yaw, step_length, step_duration) or step_length < 0 or step_duration < 0:
            return WalkAnswer(Reply.refused(MotionCode.INVALID_REQUEST, (
                f"walk_to needs finite x, y (m), yaw (rad) and step_length, step_duration >= 0 (0: defaults), "
                f"got {x!r}, {y!r}, {yaw!r}, {step_length!r}, {step_duration!r}"))), []
        if math.hypot(x, y) < GOAL_TOLERANCE[0] and abs(yaw) < GOAL_TOLERANCE[1]:
            return WalkAnswer(Reply.refused(MotionCode.INVALID_REQUEST, (
                "walk_to refused: the goal is the current stance (within 1 mm and 0.1 deg): nothing to walk"))), []
        try:
            limits = self.config.limits(step_length, step_duration)
            steps = plan_footsteps(Pose2D(float(x), float(y), float(yaw)), self.stance, limits)
        except ValueError as err:
            return WalkAnswer(Reply.refused(MotionCode.BEYOND_LIMITS, f"walk_to refused: {err}")), []
        return WalkAnswer(Reply.ok("")), timed(steps, limits)

    def plan_footsteps(self, items) -> tuple[WalkAnswer, list]:
        """World footsteps of a list of (side, x, y, yaw, single_support, double_support) in the
        stance frame (timings 0: defaults); (answer, steps). Changes nothing."""
        limits = self.config.limits()
        try:
            items = list(items)
            if not items:
                raise ValueError("a footstep list needs at least one footstep")
            world = steps_from_stance_frame([i[:4] for i in items], self.stance)
            steps = []
            for i, (s, item) in enumerate(zip(world, items)):
                ss, ds = (float(v) for v in item[4:6]) if len(item) >= 6 else (0.0, 0.0)
                if not _finite(ss, ds) or ss < 0 or ds < 0:
                    raise TypeError(f"footstep {i}: single_support and double_support must be >= 0 s (0: default)")
                steps.append(Footstep(s.side, s.x, s.y, s.yaw, s.z, ss or None, ds or None))
        except (TypeError, ValueError) as err:
            return WalkAnswer(Reply.refused(MotionCode.INVALID_REQUEST, f"footsteps refused: {err}")), []
        try:
            validate_footsteps(steps, self.stance, limits)
        except ValueError as err:
            return WalkAnswer(Reply.refused(MotionCode.BEYOND_LIMITS, f"footsteps refused: {err}")), []
        return WalkAnswer(Reply.ok("")), timed(steps, limits)

    def start(self, steps: list, t: float, what: str) -> WalkAnswer:
        """Accept planned `steps`: a new plan from t + walk_start_delay."""
        duration = step_timings(steps, self.config.limits(), self.gait)[-1].end
        self.plan = PlannedWalk(self._next_id, t + self.config.walk_start_delay, tuple(steps), duration)
        self._next_id += 1
        self.running, self.phase, self.steps_done = True, STANDING, 0
        msg = f"{what}: plan {self.plan.plan_id}, {len(steps)} steps, {duration:.2f} s from t = {self.plan.start_time:.3f} s"
        return WalkAnswer(Reply.ok(msg), self.plan.plan_id, len(steps), duration)

    def abandon(self) -> None:
        """Forget the running walk (the behavior left walking, e.g. a fall): the controller gives
        it up itself when it stops balancing."""
        self.running, self.phase = False, STANDING

    # ------------------------------------------------------------------ the tick
    def update(self, t: float) -> MotionEvent | None:
        """Follow the running walk through the controller's status; an event when it starts, ends
        or fails."""
        if not self.running:
            return None
        p, s = self.plan, self._status
        if s is None or s.plan_id != p.plan_id:
            if t > p.start_time + self.config.walk_ack_timeout:
                self.abandon()
                return MotionEvent(MotionCode.WALK_FAILED, (
                    f"walk failed: the momentum controller did not take plan {p.plan_id} within "
                    f"{self.config.walk_ack_timeout:.2f} s of its start time"))
            return None
        started = self.phase == STANDING and s.state == WalkState.WALKING
        self.steps_done = s.steps_done
        if s.state == WalkState.FAILED:
            self.abandon()
            return MotionEvent(MotionCode.WALK_FAILED, f"walk failed: {s.message}")
        if s.state == WalkState.DONE:
            self.abandon()
            return MotionEvent(MotionCode.WALK_DONE, f"plan {p.plan_id} done: {s.message}")
        if s.state == WalkState.WALKING:
            self.phase = s.phase
        if started:
            return MotionEvent(MotionCode.WALK_STARTED, f"plan {p.plan_id} started: {s.message}")
        return None

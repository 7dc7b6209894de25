"""MotionManager: the four machines of thesis 3.2.1 / Table 3.1 and the multi-contact state of 4.3.2
behind one facade, so the ROS node is a thin adapter.

    mm = MotionManager(MotionConfig.load())
    reply = mm.request_behavior("stand")                  # every request returns a Reply:
    reply = mm.set_contact("right_hand", True, 15.0)      # success, code (MotionCode), message
    out = mm.tick(t, MotionInputs(...))   # advance ramps, run the safeguards, -> MotionOutput

A rejected request changes nothing. Hands are the contact names left_hand, right_hand
(escher_core.model.names). Times are sim time in s; forces N; speeds m/s; world frame.
"""
from __future__ import annotations

import math

from escher_core.model import names
from escher_core.model.names import HANDS
from escher_core.motion.behavior import (DELOAD, DETECTION, HAND_CONTACT, NOT_SUPPORTED, STABLE,
                                          STABLE_STAND, STEPPING, TABLE_3_1, WALKING, BehaviorMachine,
                                          check_transition, normalize_behavior)
from escher_core.motion.codes import MotionCode, MotionEvent, Reply
from escher_core.motion.config import MotionConfig
from escher_core.motion.estimate import StateEstimate
from escher_core.motion.loading import HandLoad, hand_setpoints
from escher_core.motion.multi_contact import MultiContact
from escher_core.motion.machines import AttentionMachine, LocomotionMachine, ManipulationMachine
from escher_core.motion.region import SupportTracker, support_contacts
from escher_core.motion.safeguard import SlipSafeguard
from escher_core.motion.signals import MotionInputs, MotionOutput
from escher_core.motion.support import BalanceWatch
from escher_core.motion.teleop import Teleop, TeleopConfig
from escher_core.motion.walking import WalkAnswer, WalkContext, WalkingConfig, WalkSupervisor


class MotionManager(MultiContact):
    """body: escher_core.support.body.SupportBody (None: ESCHER's URDF); controller: the initial
    friction.* and limits.* of the controller (None: its parameter file's); see `support`.
    walking, teleop: the walk supervisor's and the teleoperation's settings (None: the parameter file's)."""

    def __init__(self, config: MotionConfig | None = None, walking: WalkingConfig | None = None,
                 teleop: TeleopConfig | None = None, body=None, controller: dict | None = None):
        self.config = config if config is not None else MotionConfig.load()
        self.walking = WalkSupervisor(walking if walking is not None else WalkingConfig.load())
        self.teleop = Teleop(teleop if teleop is not None else TeleopConfig.load())
        c = self.config
        self._behavior = BehaviorMachine(c.initial_behavior)
        loc, man, att = TABLE_3_1[self._behavior.state]
        self.locomotion = LocomotionMachine(loc)
        self.manipulation = ManipulationMachine(man)
        self.attention = AttentionMachine(att)
        self.safeguard = SlipSafeguard(c.slip_velocity_threshold, c.slip_debounce_time)
        self.balance = BalanceWatch(c)
        self.support = SupportTracker(body, c.support_region_rate, c.support_position_tolerance,
                                      c.support_angle_tolerance, controller)
        self.estimate = StateEstimate(c.state_timeout)
        self._loads: dict[str, HandLoad] = {}
        self._t: float | None = None
        self._message = MotionEvent(MotionCode.STARTED, f"started in {self._behavior.state}")
        self._events: list[MotionEvent] = []
        self._auto_stand_done = c.auto_stand_time < 0

    # ------------------------------------------------------------------ read-only state
    @property
    def behavior(self) -> str:
        return self._behavior.state


    def _stable(self, need_stand_time: bool) -> tuple[MotionCode, str]:
        """The stable-stand condition of 3.2.1 on the last state estimate."""
        c, entered = self.config, self._behavior.entered_at
        stood = self._t - (entered if entered is not None else self._t) if need_stand_time else None
        return self.estimate.stable(self._t, self.support, c.stable_dcm_margin, c.stable_tilt_limit,
                                    stood, c.min_stand_time)

    # ------------------------------------------------------------------ transitions
    def _note(self, code: MotionCode, message: str, event: bool = True) -> None:
        """The state's message (MotionState.message / code); an event of this tick too."""
        self._message = MotionEvent(code, message)
        if event:
            self._events.append(self._message)

    def _enter(self, behavior: str, code: MotionCode, reason: str) -> None:
        self._behavior.enter(behavior, self._t)
        loc, man, att = TABLE_3_1[behavior]
        self.locomotion.enter(loc)
        self.manipulation.enter(man)
        self.attention.enter(att)
        if behavior != "multi_contact":
            self._loads.clear()
            self.safeguard.resume()      # a suspension never outlives the multi-contact it was for
        self.balance.fall.reset()
        if behavior not in WALKING | STEPPING:
            self.walking.abandon()
        self.teleop.entered(behavior, man, att, self._t)
        self._note(code, reason)

    def request_behavior(self, name) -> Reply:
        """set_behavior. A refused request changes nothing."""
        try:
            to = normalize_behavior(name)
        except ValueError as err:
            return Reply.refused(MotionCode.INVALID_REQUEST, str(err))
        frm = self.behavior
        if to == frm:
            if self.leaving_multi_contact:
                return Reply.refused(MotionCode.LEAVING_MULTI_CONTACT,
                                     "multi_contact is being left (hands deloading); it cannot be kept")
            return Reply.ok(f"already in {to}")
        if to in NOT_SUPPORTED:
            return Reply.refused(MotionCode.NOT_SUPPORTED, f"{to} is not supported yet: {NOT_SUPPORTED[to]}")
        chk = check_transition(frm, to)
        twins = {frm, to} <= WALKING or {frm, to} <= STEPPING
        if self.walking.running and chk.how != DETECTION and not twins:
            return Reply.refused(MotionCode.WALKING, (
                f"{frm} -> {to} refused: plan {self.walking.plan_id} is being walked ({self.walking.steps_done} "
                f"of {self.walking.steps_planned} steps); wait until it ends"))
        if chk.how == DETECTION:
            return Reply.refused(MotionCode.DETECTION_ONLY, f"{to} is entered only by fall detection, never by request")
        if not chk.legal:
            return Reply.refused(MotionCode.ILLEGAL_TRANSITION, chk.reason)
        if chk.how in (STABLE, STABLE_STAND):
            code, why = self._stable(need_stand_time=chk.how == STABLE_STAND)
            if code != MotionCode.OK:
                return Reply.refused(code, f"cannot enter {to}: {why}")
        if chk.how == HAND_CONTACT:
            return Reply.refused(MotionCode.NEEDS_CONTACT, (
                "multi_contact is entered by signalling a hand contact: call set_contact(hand="
                f"{'|'.join(HANDS)}, in_contact=true, normal_force) in stand_manipulate"))
        if chk.how == DELOAD:
            if self.leaving_multi_contact:
                return Reply.ok("already deloading the hands; stand_manipulate follows")
            for load in self._loads.values():
                load.release()
            msg = (f"deloading {', '.join(sorted(self._loads))} over >= {self.config.load_ramp_time:.2f} s; "
                   "then stand_manipulate")
            self._note(MotionCode.REQUESTED, msg, event=False)
            self._auto_stand_done = True
            return Reply.ok(msg)
        self._enter(to, MotionCode.REQUESTED, f"{frm} -> {to} (requested)")
        self._auto_stand_done = True
        return Reply.ok(f"{frm} -> {to}")

    def walk_to(self, x, y, yaw, step_length=0.0, step_duration=0.0) -> WalkAnswer:
        """walk_to: walk to (x, y, yaw) of the stance frame (m, rad); 0 = default step length / time."""
        return self._walk(self.walking.walk_to(self._walk_context(), x, y, yaw, step_length, step_duration))

    def footsteps(self, items) -> WalkAnswer:
        """footsteps: step (side, x, y, yaw[, single_support, double_support]) items of the stance frame."""
        return self._walk(self.walking.footsteps(self._walk_context(), items))

    def _walk_context(self) -> WalkContext:
        fresh = self.estimate.fresh(self.walking.stance_t, self._t)
        return WalkContext(self.behavior, self._t, self._stable(need_stand_time=False), fresh)

    def _walk(self, answer: WalkAnswer) -> WalkAnswer:
        if answer.reply.success:
            self._note(MotionCode.REQUESTED, answer.reply.message, event=False)
        return answer

    def hand_pose_target(self, position, quaternion, frame_id: str = "") -> Reply:
        """motion_manager/hand_pose_target (Stand Cartesian Teleop): a palm pose, world or pelvis frame."""
        return self.teleop.hand_target(position, quaternion, frame_id, self.manipulation.state, self._t)

    def look_at(self, point, frame_id: str = "") -> Reply:
        """motion_manager/look_at (Look): a point, world or pelvis frame."""
        return self.teleop.look_target(point, frame_id, self.attention.state)

    # ------------------------------------------------------------------ the tick
    def tick(self, t: float, inputs: MotionInputs | None = None) -> MotionOutput:
        """Advance to sim time t (s) with a new state estimate; returns what the controller consumes."""
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"tick time must be finite, got {t}")
        self._events = []
        dt = 0.0 if self._t is None else t - self._t
        if dt < 0.0:
            self._events.append(MotionEvent(MotionCode.TIME_WENT_BACK,
                                            f"time went back by {-dt:.3f} s (sim reset?); ramps hold"))
            dt = 0.0
            self._behavior.entered_at = t
            self.balance.reset()
            self.safeguard.clear_timers()
        self._t = t
        if self._behavior.entered_at is None:
            self._behavior.entered_at = t
        self.estimate.ingest(t, inputs)
        if inputs is not None:
            self.walking.ingest(t, inputs.sole_poses, inputs.walk_status)
            self.teleop.ingest(inputs.joint_names, inputs.joint_positions, inputs.frames, inputs.neck_limits)
        c, est = self.config, self.estimate
        # fall detection: DCM out of the support region or the base tipping over; the CoM's report
        armed = self.behavior != "fall" and (self.locomotion.controller_active or c.fall_detection_in_joint_hold)
        if armed and est.fresh(est.t, t) and est.t == t:
            moved, reason = self.balance.update(t, self.support, est)
            if moved:
                self._note(moved.code, moved.message)
            if reason:
                self._enter("fall", MotionCode.FALL_DETECTED, f"{self.behavior} -> fall: {reason}")
        elif not armed:
            self.balance.reset()
        if self.behavior == "multi_contact":
            self._tick_multi_contact(t, dt)
        for event in (self.walking.update(t), self.teleop.update(t)):
            if event is not None and event.code == MotionCode.SOFT_STOP_DONE and self.behavior == "soft_stop":
                self._enter("stand", event.code, event.message)
            elif event is not None:
                self._note(event.code, event.message)
        self.locomotion.phase = self.walking.phase
        if not self._auto_stand_done and t >= c.auto_stand_time:
            if self.behavior != "stand_prep":
                self._auto_stand_done = True
            elif self.request_behavior("stand").success:
                self._events.append(MotionEvent(MotionCode.AUTO_STAND, f"auto stand at t = {t:.3f} s"))
        out = self.output()
        if self.support.due(t):    # at most support_region_rate per s; recomputed only on a change
            self.support.update(t, support_contacts(out), est.frames if est.fresh(est.t, t) else None)
        return out

    # ------------------------------------------------------------------ outputs
    def output(self) -> MotionOutput:
        """The current outputs without advancing time."""
        active = self.locomotion.controller_active
        hands = hand_setpoints(self._loads, self.manipulation, self.config)
        contacts = {}
        if active:
            contacts = {f: 1.0 for f in names.FEET}
            contacts.update({h: hands[h].weight for h in HANDS if hands[h].in_contact})
        loc, man, att = self.locomotion.state, self.manipulation.state, self.attention.state
        return MotionOutput(t=self._t, behavior=self.behavior, locomotion=loc, manipulation=man,
                            attention=att, controller_active=active, contacts=contacts, hands=hands,
                            slip_safeguard_suspended=self.safeguard.suspended, message=self._message.message,
                            code=self._message.code, events=tuple(self._events), gait_phase=self.locomotion.phase,
                            plan_id=self.walking.plan_id, steps_done=self.walking.steps_done,
                            steps_planned=self.walking.steps_planned, footstep_plan=self.walking.plan,
                            hand_poses=dict(self.teleop.hand), look=self.teleop.look, posture=self.teleop.posture)

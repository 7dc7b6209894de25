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

import numpy as np

from escher_core.model import names
from escher_core.model.names import HANDS
from escher_core.motion.behavior import (DELOAD, DETECTION, HAND_CONTACT, NOT_SUPPORTED, STABLE,
                                          STABLE_STAND, TABLE_3_1, BehaviorMachine, check_transition,
                                          normalize_behavior)
from escher_core.motion.codes import MotionCode, MotionEvent, Reply
from escher_core.motion.config import MotionConfig
from escher_core.motion.estimate import StateEstimate
from escher_core.motion.loading import DELOADING, RELEASED, HandLoad, contact_request_problem
from escher_core.motion.machines import AttentionMachine, LocomotionMachine, ManipulationMachine
from escher_core.motion.region import SupportTracker, support_contacts
from escher_core.motion.safeguard import SlipSafeguard
from escher_core.motion.signals import HandSetpoint, MotionInputs, MotionOutput
from escher_core.motion.support import BalanceWatch


class MotionManager:
    """body: escher_core.support.body.SupportBody (None: ESCHER's URDF); controller: the initial
    friction.* and limits.* of the controller (None: its parameter file's); see `support`."""

    def __init__(self, config: MotionConfig | None = None, body=None, controller: dict | None = None):
        self.config = config if config is not None else MotionConfig.load()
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

    @property
    def leaving_multi_contact(self) -> bool:
        """In multi_contact with every hand deloading: stand_manipulate follows."""
        return (self.behavior == "multi_contact" and bool(self._loads)
                and all(l.phase in (DELOADING, RELEASED) for l in self._loads.values()))

    def hand_load(self, hand: str) -> HandLoad | None:
        return self._loads.get(names.check_hand(hand))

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

    def set_contact(self, hand, in_contact, normal_force=0.0) -> Reply:
        """set_contact: signal (or release) a hand contact; refusals change nothing."""
        problem = contact_request_problem(hand, in_contact, normal_force, self.config.default_normal_force)
        if problem:
            return Reply.refused(MotionCode.INVALID_REQUEST, problem)
        if in_contact:
            return self._load(hand, float(normal_force) or self.config.default_normal_force)
        return self._release(hand)

    def _load(self, hand: str, target: float) -> Reply:
        c, b = self.config, self.behavior
        if target > c.max_normal_force:
            return Reply.refused(MotionCode.FORCE_LIMIT,
                                 f"normal_force {target:.1f} N exceeds the limit of {c.max_normal_force:.1f} N")
        if b not in ("stand_manipulate", "multi_contact"):
            return Reply.refused(MotionCode.WRONG_BEHAVIOR, (
                "hand contacts are signalled in stand_manipulate (entering multi_contact) or multi_contact; "
                f"current behavior is {b}"))
        if self.leaving_multi_contact:
            return Reply.refused(MotionCode.LEAVING_MULTI_CONTACT,
                                 "multi_contact is being left (hands deloading); wait for stand_manipulate")
        load = self._loads.get(hand)
        if load is not None:
            if load.phase in (DELOADING, RELEASED):
                return Reply.refused(MotionCode.HAND_DELOADING, f"{hand} is deloading; wait until it is released")
            load.retarget(target)
            msg = f"{hand} normal force target {target:.1f} N"
            self._note(MotionCode.REQUESTED, msg, event=False)
            return Reply.ok(msg)
        code, why = self._stable(need_stand_time=False)
        if code == MotionCode.OK:
            code, why = self.estimate.hand_still(self._t, hand, c.slip_velocity_threshold)
        if code != MotionCode.OK:
            return Reply.refused(code, f"cannot load {hand}: {why}")
        self._loads[hand] = HandLoad(hand, target, c.load_ramp_time, c.max_hand_force_rate)
        t_load = max(c.load_ramp_time, target / c.max_hand_force_rate)
        msg = f"loading {hand} to {target:.1f} N over {t_load:.2f} s"
        if b == "stand_manipulate":
            self._enter("multi_contact", MotionCode.REQUESTED, f"stand_manipulate -> multi_contact: {msg}")
        else:
            self._note(MotionCode.REQUESTED, msg, event=False)
        return Reply.ok(msg)

    def _release(self, hand: str) -> Reply:
        b = self.behavior
        load = self._loads.get(hand) if b == "multi_contact" else None
        if load is None:
            return Reply.refused(MotionCode.NOT_IN_CONTACT, f"{hand} is not in contact (behavior {b})")
        if load.phase in (DELOADING, RELEASED):
            return Reply.ok(f"{hand} is already deloading")
        load.release()
        msg = f"deloading {hand}"
        if self.leaving_multi_contact:
            msg += "; then stand_manipulate"
        self._note(MotionCode.REQUESTED, msg, event=False)
        return Reply.ok(msg)

    def suspend_slip_safeguard(self, suspend, by: str = "") -> Reply:
        """Suspend (True) or resume (False) the slip safeguard. Suspension needs multi_contact and
        ends with it."""
        if not isinstance(suspend, (bool, np.bool_)):
            return Reply.refused(MotionCode.INVALID_REQUEST, f"suspend must be true or false, got {suspend!r}")
        if not suspend:
            was = self.safeguard.suspended
            self.safeguard.resume()
            return Reply.ok("slip safeguard resumed" if was else "slip safeguard was active")
        if self.behavior != "multi_contact" or self.leaving_multi_contact:
            return Reply.refused(MotionCode.WRONG_BEHAVIOR, (
                f"the slip safeguard is suspended only during multi_contact; behavior is {self.behavior}"))
        self.safeguard.suspend(by)
        return Reply.ok("slip safeguard suspended" + (f" by {by}" if by else ""))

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
        if not self._auto_stand_done and t >= c.auto_stand_time:
            if self.behavior != "stand_prep":
                self._auto_stand_done = True
            elif self.request_behavior("stand").success:
                self._events.append(MotionEvent(MotionCode.AUTO_STAND, f"auto stand at t = {t:.3f} s"))
        out = self.output()
        if self.support.due(t):    # at most support_region_rate per s; recomputed only on a change
            self.support.update(t, support_contacts(out), est.frames if est.fresh(est.t, t) else None)
        return out

    def _tick_multi_contact(self, t: float, dt: float) -> None:
        c, est = self.config, self.estimate
        speeds_fresh = est.fresh(est.speed_t, t)
        for hand in list(self._loads):
            reason = self.safeguard.update(t, hand, est.hand_speeds.get(hand) if speeds_fresh else None)
            if reason:
                del self._loads[hand]                  # dropped at once: the contact is not there
                self.safeguard.forget(hand)
                for other in self._loads.values():
                    other.release()
                self._note(MotionCode.SLIP_DETECTED, reason)
                if not self._loads:
                    self._enter("stand_manipulate", MotionCode.SLIP_DETECTED,
                                f"multi_contact -> stand_manipulate: {reason}")
                    return
        if self._loads and not self.leaving_multi_contact and not (est.fresh(est.t, t) and speeds_fresh):
            for load in self._loads.values():
                load.release()
            self._note(MotionCode.STATE_ESTIMATE_STALE,
                       f"state estimate older than {c.state_timeout:.2f} s: deloading the hands")
        for hand in list(self._loads):
            # a hand deloaded to 0 N on the previous tick was published once with F_N = 0, w = 0;
            # only now is its contact dropped
            if self._loads[hand].phase == RELEASED:
                del self._loads[hand]
                self.safeguard.forget(hand)
                self._events.append(MotionEvent(MotionCode.HAND_RELEASED, f"{hand} deloaded and released"))
            else:
                self._loads[hand].advance(dt)
        if not self._loads:
            self._enter("stand_manipulate", MotionCode.HAND_RELEASED, "multi_contact -> stand_manipulate: hands deloaded")

    # ------------------------------------------------------------------ outputs
    def output(self) -> MotionOutput:
        """The current outputs without advancing time."""
        c = self.config
        active = self.locomotion.controller_active
        hands = {h: HandSetpoint.of(h, self._loads.get(h), lambda w: self.manipulation.hand_task_weight(
            w, c.hand_task_weight_free, c.hand_task_weight_contact)) for h in HANDS}
        contacts = {}
        if active:
            contacts = {f: 1.0 for f in names.FEET}
            contacts.update({h: hands[h].weight for h in HANDS if hands[h].in_contact})
        loc, man, att = self.locomotion.state, self.manipulation.state, self.attention.state
        return MotionOutput(t=self._t, behavior=self.behavior, locomotion=loc, manipulation=man,
                            attention=att, controller_active=active, contacts=contacts, hands=hands,
                            slip_safeguard_suspended=self.safeguard.suspended, message=self._message.message,
                            code=self._message.code, events=tuple(self._events))

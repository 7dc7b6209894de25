"""The motion manager's multi-contact state (thesis 4.3.2): signalling and releasing hand contacts,
their slow loading and deloading, the slip safeguard. A part of MotionManager (manager.py), in its
own file: the methods use the manager's state (behavior, loads, estimate, safeguard, _enter, _note).
"""
from __future__ import annotations

from escher_core.model import names
from escher_core.motion.codes import MotionCode, MotionEvent, Reply
from escher_core.motion.loading import DELOADING, RELEASED, HandLoad, contact_request_problem


class MultiContact:
    """Mixin of MotionManager: hand contacts."""

    @property
    def leaving_multi_contact(self) -> bool:
        """In multi_contact with every hand deloading: stand_manipulate follows."""
        return (self.behavior == "multi_contact" and bool(self._loads)
                and all(l.phase in (DELOADING, RELEASED) for l in self._loads.values()))

    def hand_load(self, hand: str) -> HandLoad | None:
        return self._loads.get(names.check_hand(hand))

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
        """Suspend (True) or resume (False) the slip safeguard; suspension needs multi_contact and ends with it."""
        in_multi_contact = self.behavior == "multi_contact" and not self.leaving_multi_contact
        return self.safeguard.request(suspend, by, in_multi_contact, self.behavior)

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

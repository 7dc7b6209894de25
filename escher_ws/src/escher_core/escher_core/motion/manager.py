"""MotionManager: the four machines of thesis 3.2.1 / Table 3.1 and the multi-contact state of 4.3.2
behind one facade, so the ROS node is a thin adapter.

    mm = MotionManager(MotionConfig())
    ok, why = mm.request_behavior("stand")          # every request returns (success, message)
    ok, why = mm.set_contact("right", True, 15.0)   # in stand_manipulate: enter multi_contact
    out = mm.tick(t, MotionInputs(...))             # advance ramps, run the safeguards, -> MotionOutput

A rejected request changes nothing. Times are sim time in s; forces N; speeds m/s; world frame.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from escher_core.motion.behavior import (DELOAD, DETECTION, HAND_CONTACT, NOT_SUPPORTED, STABLE,
                                          STABLE_STAND, TABLE_3_1, BehaviorMachine, check_transition,
                                          normalize_behavior)
from escher_core.motion.config import MotionConfig
from escher_core.motion.loading import DELOADING, RELEASED, HandLoad
from escher_core.motion.machines import AttentionMachine, LocomotionMachine, ManipulationMachine
from escher_core.motion.safeguard import SlipSafeguard
from escher_core.motion.support import FallDetector, convex_hull, signed_distance, tilt_angle

HANDS = ("left", "right")
HAND_CONTACT_NAME = {"left": "left_hand", "right": "right_hand"}
FOOT_CONTACTS = ("left_foot", "right_foot")


def normalize_hand(hand) -> str:
    """'left' / 'right' (also accepts 'left_hand', 'right_hand'); ValueError otherwise."""
    if isinstance(hand, str):
        key = hand.strip().lower()
        key = key[:-5] if key.endswith("_hand") else key
        if key in HANDS:
            return key
    raise ValueError(f"unknown hand {hand!r}; accepted: 'left', 'right'")


@dataclass
class MotionInputs:
    """What the caller computes from joint states, odometry and kinematics for one tick.

    dcm: DCM (x, y[, z]) in the world, m. support_points: foot contact points (n, 2|3) in the
    world, m. hand_points: palm contact-frame origins {hand: (x, y[, z])}, m. hand_speeds: linear
    speed of each palm frame in the world {hand: m/s}. base_orientation: pelvis quaternion x y z w.
    Missing or non-finite values count as unknown.
    """

    dcm: object = None
    support_points: object = None
    hand_points: dict | None = None
    hand_speeds: dict | None = None
    base_orientation: object = None


@dataclass(frozen=True)
class HandSetpoint:
    """What the controller gets for one hand: normal force (N) along the palm contact normal z,
    contact weight in [0, 1], and the hand task weight scale in [0, 1]."""

    hand: str
    in_contact: bool
    phase: str
    normal_force: float
    target_force: float
    weight: float
    task_weight: float

    @property
    def force(self) -> tuple[float, float, float]:
        """Desired force in the palm contact frame (N): (0, 0, F_N)."""
        return (0.0, 0.0, self.normal_force)


@dataclass(frozen=True)
class MotionOutput:
    t: float | None
    behavior: str
    locomotion: str
    manipulation: str
    attention: str
    controller_active: bool               # False: joint hold (stand_prep, idle, fall)
    contacts: dict                        # ContactSet: {"left_foot": 1.0, ..., "right_hand": w}
    hands: dict                           # {"left": HandSetpoint, "right": HandSetpoint}
    slip_safeguard_suspended: bool
    message: str                          # why the last transition happened
    events: tuple = field(default_factory=tuple)   # what happened during this tick

    @property
    def hand_contacts(self) -> dict:
        """{hand: contact weight} of the hands in contact (for MotionState)."""
        return {h: s.weight for h, s in self.hands.items() if s.in_contact}


def _xy(value) -> np.ndarray | None:
    if value is None:
        return None
    a = np.asarray(value, dtype=float).reshape(-1)
    if a.size < 2 or not np.all(np.isfinite(a[:2])):
        return None
    return a[:2].copy()


class MotionManager:
    def __init__(self, config: MotionConfig | None = None):
        self.config = config if config is not None else MotionConfig()
        c = self.config
        self._behavior = BehaviorMachine(c.initial_behavior)
        loc, man, att = TABLE_3_1[self._behavior.state]
        self.locomotion = LocomotionMachine(loc)
        self.manipulation = ManipulationMachine(man)
        self.attention = AttentionMachine(att)
        self.safeguard = SlipSafeguard(c.slip_velocity_threshold, c.slip_debounce_time)
        self.fall_detector = FallDetector(c.fall_dcm_margin, c.fall_tilt_limit, c.fall_debounce_time)
        self._loads: dict[str, HandLoad] = {}
        self._t: float | None = None
        self._message = f"started in {self._behavior.state}"
        self._events: list[str] = []
        self._auto_stand_done = c.auto_stand_time < 0
        # last state estimate
        self._est_t: float | None = None
        self._speed_t: float | None = None
        self._dcm: np.ndarray | None = None
        self._feet: np.ndarray | None = None
        self._hand_points: dict[str, np.ndarray] = {}
        self._hand_speeds: dict[str, float] = {}
        self._tilt: float | None = None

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
        return self._loads.get(normalize_hand(hand))

    # ------------------------------------------------------------------ state estimate
    def _fresh(self, stamp: float | None) -> bool:
        return stamp is not None and self._t is not None and self._t - stamp <= self.config.state_timeout

    def _ingest(self, t: float, inputs: MotionInputs | None) -> None:
        if inputs is None:
            return
        dcm = _xy(inputs.dcm)
        feet = None
        if inputs.support_points is not None:
            pts = np.asarray(inputs.support_points, dtype=float)
            if pts.ndim == 2 and pts.shape[0] >= 3 and pts.shape[1] >= 2 and np.all(np.isfinite(pts[:, :2])):
                feet = pts[:, :2].copy()
        tilt = None
        if inputs.base_orientation is not None:
            try:
                tilt = tilt_angle(inputs.base_orientation)
            except (ValueError, TypeError):
                tilt = None
        if dcm is not None and feet is not None and tilt is not None:
            self._dcm, self._feet, self._tilt, self._est_t = dcm, feet, tilt, t
            self._hand_points = {}
            for h, p in (inputs.hand_points or {}).items():
                xy = _xy(p)
                if xy is not None and h in HANDS:
                    self._hand_points[h] = xy
        speeds = {}
        for h, s in (inputs.hand_speeds or {}).items():
            if h in HANDS and s is not None and math.isfinite(float(s)) and float(s) >= 0.0:
                speeds[h] = float(s)
        if all(h in speeds for h in HANDS):
            self._hand_speeds, self._speed_t = speeds, t

    def dcm_distance(self, with_hands: bool = True) -> float | None:
        """Signed distance (m, > 0 inside) of the last DCM to the support polygon: the feet, plus
        the palms of the hands in contact when with_hands."""
        if self._dcm is None or self._feet is None:
            return None
        pts = [self._feet]
        if with_hands:
            pts += [self._hand_points[h][None, :] for h in self._loads if h in self._hand_points]
        return signed_distance(self._dcm, convex_hull(np.vstack(pts)))

    def _stable(self, need_stand_time: bool) -> tuple[bool, str]:
        """The stable-stand condition of 3.2.1 on the last state estimate."""
        c = self.config
        if not self._fresh(self._est_t):
            return False, (f"no state estimate (DCM, support polygon, base orientation) newer than "
                           f"{c.state_timeout:.2f} s")
        d = self.dcm_distance(with_hands=True)
        if d < c.stable_dcm_margin:
            return False, (f"the robot is not stable: DCM is {d:+.3f} m from the support polygon edge "
                           f"(needs >= {c.stable_dcm_margin:.3f} m inside)")
        if self._tilt > c.stable_tilt_limit:
            return False, (f"the robot is not stable: base tilt {self._tilt:.3f} rad > "
                           f"{c.stable_tilt_limit:.3f} rad")
        if need_stand_time:
            stood = self._t - (self._behavior.entered_at if self._behavior.entered_at is not None else self._t)
            if stood + 1e-9 < c.min_stand_time:
                return False, (f"the robot has stood for {stood:.2f} s; a stable stand of "
                               f"{c.min_stand_time:.2f} s is needed first")
        return True, ""

    def _hand_still(self, hand: str) -> tuple[bool, str]:
        c = self.config
        if not self._fresh(self._speed_t):
            return False, f"no hand velocity newer than {c.state_timeout:.2f} s: the slip safeguard could not watch the {hand} hand"
        s = self._hand_speeds[hand]
        if s > c.slip_velocity_threshold:
            return False, (f"the {hand} hand moves at {s:.3f} m/s (> {c.slip_velocity_threshold:.3f} m/s): "
                           "hold it still on the surface before signalling contact")
        return True, ""

    # ------------------------------------------------------------------ transitions
    def _enter(self, behavior: str, reason: str) -> None:
        self._behavior.enter(behavior, self._t)
        loc, man, att = TABLE_3_1[behavior]
        self.locomotion.enter(loc)
        self.manipulation.enter(man)
        self.attention.enter(att)
        if behavior != "multi_contact":
            self._loads.clear()
            self.safeguard.resume()      # a suspension never outlives the multi-contact it was for
        self.fall_detector.reset()
        self._message = reason
        self._events.append(reason)

    def request_behavior(self, name) -> tuple[bool, str]:
        """set_behavior: (success, message). A refused request changes nothing."""
        try:
            to = normalize_behavior(name)
        except ValueError as err:
            return False, str(err)
        frm = self.behavior
        if to == frm:
            if self.leaving_multi_contact:
                return False, "multi_contact is being left (hands deloading); it cannot be kept"
            return True, f"already in {to}"
        if to in NOT_SUPPORTED:
            return False, f"{to} is not supported yet: {NOT_SUPPORTED[to]}"
        chk = check_transition(frm, to)
        if chk.how == DETECTION:
            return False, f"{to} is entered only by fall detection, never by request"
        if not chk.legal:
            return False, chk.reason
        if chk.how in (STABLE, STABLE_STAND):
            ok, why = self._stable(need_stand_time=chk.how == STABLE_STAND)
            if not ok:
                return False, f"cannot enter {to}: {why}"
        if chk.how == HAND_CONTACT:
            return False, ("multi_contact is entered by signalling a hand contact: call "
                           "set_contact(hand='left'|'right', in_contact=true, normal_force) in stand_manipulate")
        if chk.how == DELOAD:
            if self.leaving_multi_contact:
                return True, "already deloading the hands; stand_manipulate follows"
            for load in self._loads.values():
                load.release()
            msg = (f"deloading {', '.join(sorted(self._loads))} hand(s) over >= {self.config.load_ramp_time:.2f} s; "
                   "then stand_manipulate")
            self._message = msg
            self._auto_stand_done = True
            return True, msg
        self._enter(to, f"{frm} -> {to} (requested)")
        self._auto_stand_done = True
        return True, f"{frm} -> {to}"

    def set_contact(self, hand, in_contact, normal_force=0.0) -> tuple[bool, str]:
        """set_contact: signal (or release) a hand contact. (success, message); refusals change nothing."""
        c = self.config
        try:
            hand = normalize_hand(hand)
        except ValueError as err:
            return False, str(err)
        if not isinstance(in_contact, (bool, np.bool_)):
            return False, f"in_contact must be true or false, got {in_contact!r}"
        if isinstance(normal_force, bool) or not isinstance(normal_force, (int, float, np.floating, np.integer)):
            return False, f"normal_force must be a number of N, got {normal_force!r}"
        f = float(normal_force)
        if not math.isfinite(f):
            return False, f"normal_force must be finite, got {normal_force!r}"
        if f < 0.0:
            return False, (f"normal_force must be >= 0 N (0 selects the default "
                           f"{c.default_normal_force:.1f} N), got {f} N")
        b = self.behavior
        if in_contact:
            target = c.default_normal_force if f == 0.0 else f
            if target > c.max_normal_force:
                return False, f"normal_force {target:.1f} N exceeds the limit of {c.max_normal_force:.1f} N"
            if b not in ("stand_manipulate", "multi_contact"):
                return False, (f"hand contacts are signalled in stand_manipulate (entering multi_contact) "
                               f"or multi_contact; current behavior is {b}")
            if self.leaving_multi_contact:
                return False, "multi_contact is being left (hands deloading); wait for stand_manipulate"
            load = self._loads.get(hand)
            if load is not None:
                if load.phase in (DELOADING, RELEASED):
                    return False, f"the {hand} hand is deloading; wait until it is released"
                load.retarget(target)
                msg = f"{hand} hand normal force target {target:.1f} N"
                self._message = msg
                return True, msg
            ok, why = self._stable(need_stand_time=False)
            if ok:
                ok, why = self._hand_still(hand)
            if not ok:
                return False, f"cannot load the {hand} hand: {why}"
            self._loads[hand] = HandLoad(hand, target, c.load_ramp_time, c.max_hand_force_rate)
            t_load = max(c.load_ramp_time, target / c.max_hand_force_rate)
            msg = f"loading the {hand} hand to {target:.1f} N over {t_load:.2f} s"
            if b == "stand_manipulate":
                self._enter("multi_contact", f"stand_manipulate -> multi_contact: {msg}")
            else:
                self._message = msg
            return True, msg
        # release
        load = self._loads.get(hand) if b == "multi_contact" else None
        if load is None:
            return False, f"the {hand} hand is not in contact (behavior {b})"
        if load.phase in (DELOADING, RELEASED):
            return True, f"the {hand} hand is already deloading"
        load.release()
        msg = f"deloading the {hand} hand"
        if self.leaving_multi_contact:
            msg += "; then stand_manipulate"
        self._message = msg
        return True, msg

    def suspend_slip_safeguard(self, suspend, by: str = "") -> tuple[bool, str]:
        """Suspend (True) or resume (False) the slip safeguard. Suspension needs multi_contact and
        ends with it."""
        if not isinstance(suspend, (bool, np.bool_)):
            return False, f"suspend must be true or false, got {suspend!r}"
        if not suspend:
            was = self.safeguard.suspended
            self.safeguard.resume()
            return True, "slip safeguard resumed" if was else "slip safeguard was active"
        if self.behavior != "multi_contact" or self.leaving_multi_contact:
            return False, f"the slip safeguard is suspended only during multi_contact; behavior is {self.behavior}"
        self.safeguard.suspend(by)
        return True, "slip safeguard suspended" + (f" by {by}" if by else "")

    # ------------------------------------------------------------------ the tick
    def tick(self, t: float, inputs: MotionInputs | None = None) -> MotionOutput:
        """Advance to sim time t (s) with a new state estimate; returns what the controller consumes."""
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"tick time must be finite, got {t}")
        self._events = []
        dt = 0.0 if self._t is None else t - self._t
        if dt < 0.0:
            self._events.append(f"time went back by {-dt:.3f} s (sim reset?); ramps hold")
            dt = 0.0
            self._behavior.entered_at = t
            self.fall_detector.reset()
            self.safeguard.clear_timers()
        self._t = t
        if self._behavior.entered_at is None:
            self._behavior.entered_at = t
        self._ingest(t, inputs)
        c = self.config
        # fall detection: DCM out of the support region or the base tipping over
        armed = self.behavior != "fall" and (self.locomotion.controller_active or c.fall_detection_in_joint_hold)
        if armed and self._fresh(self._est_t) and self._est_t == t:
            reason = self.fall_detector.update(t, self.dcm_distance(with_hands=True), self._tilt)
            if reason:
                self._enter("fall", f"{self.behavior} -> fall: {reason}")
        elif not armed:
            self.fall_detector.reset()
        if self.behavior == "multi_contact":
            self._tick_multi_contact(t, dt)
        if not self._auto_stand_done and t >= c.auto_stand_time:
            if self.behavior != "stand_prep":
                self._auto_stand_done = True
            else:
                ok, msg = self.request_behavior("stand")
                if ok:
                    self._events.append(f"auto stand at t = {t:.3f} s")
        return self.output()

    def _tick_multi_contact(self, t: float, dt: float) -> None:
        c = self.config
        speeds_fresh = self._fresh(self._speed_t)
        for hand in list(self._loads):
            reason = self.safeguard.update(t, hand, self._hand_speeds.get(hand) if speeds_fresh else None)
            if reason:
                del self._loads[hand]                  # dropped at once: the contact is not there
                self.safeguard.forget(hand)
                for other in self._loads.values():
                    other.release()
                self._message = reason
                self._events.append(reason)
                if not self._loads:
                    self._enter("stand_manipulate", f"multi_contact -> stand_manipulate: {reason}")
                    return
        if self._loads and not self.leaving_multi_contact and not (self._fresh(self._est_t) and speeds_fresh):
            for load in self._loads.values():
                load.release()
            msg = f"state estimate older than {c.state_timeout:.2f} s: deloading the hands"
            self._message = msg
            self._events.append(msg)
        for hand in list(self._loads):
            # a hand deloaded to 0 N on the previous tick was published once with F_N = 0, w = 0;
            # only now is its contact dropped
            if self._loads[hand].phase == RELEASED:
                del self._loads[hand]
                self.safeguard.forget(hand)
                self._events.append(f"{hand} hand deloaded and released")
            else:
                self._loads[hand].advance(dt)
        if not self._loads:
            self._enter("stand_manipulate", "multi_contact -> stand_manipulate: hands deloaded")

    # ------------------------------------------------------------------ outputs
    def output(self) -> MotionOutput:
        """The current outputs without advancing time."""
        c = self.config
        active = self.locomotion.controller_active
        hands = {}
        for h in HANDS:
            load = self._loads.get(h)
            w = load.weight if load else 0.0
            hands[h] = HandSetpoint(
                hand=h, in_contact=load is not None, phase=load.phase if load else "free",
                normal_force=load.force if load else 0.0,
                target_force=load.target_force if load else 0.0, weight=w,
                task_weight=self.manipulation.hand_task_weight(
                    w if load else 0.0, c.hand_task_weight_free, c.hand_task_weight_contact))
        contacts = {}
        if active:
            contacts = {f: 1.0 for f in FOOT_CONTACTS}
            for h in HANDS:
                if hands[h].in_contact:
                    contacts[HAND_CONTACT_NAME[h]] = hands[h].weight
        loc, man, att = self.locomotion.state, self.manipulation.state, self.attention.state
        return MotionOutput(t=self._t, behavior=self.behavior, locomotion=loc, manipulation=man,
                            attention=att, controller_active=active, contacts=contacts, hands=hands,
                            slip_safeguard_suspended=self.safeguard.suspended, message=self._message,
                            events=tuple(self._events))

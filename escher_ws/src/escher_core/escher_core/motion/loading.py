"""Slow loading and deloading of a hand contact (thesis 4.3.2).

A hand contact has a normal-force setpoint F_N (N, along the palm contact normal) and a contact
weight w in [0, 1]. Loading ramps w from 0 to 1 and F_N from 0 to the target, each over at least
`ramp_time` s, F_N never faster than the arm force-rate limit; deloading ramps F_N to 0 with w
following it down, so the contact is dropped only once it carries no force.
"""
from __future__ import annotations

import math

import numpy as np

from escher_core.model import names

LOADING, LOADED, DELOADING, RELEASED = "loading", "loaded", "deloading", "released"


def contact_request_problem(hand, in_contact, normal_force, default_force: float) -> str:
    """'' when a set_contact request is well formed (a hand contact name, a bool, a finite
    normal_force >= 0 N, 0 selecting `default_force`), else what is wrong and what is accepted."""
    try:
        names.check_hand(hand)
    except ValueError as err:
        return str(err)
    if not isinstance(in_contact, (bool, np.bool_)):
        return f"in_contact must be true or false, got {in_contact!r}"
    if isinstance(normal_force, bool) or not isinstance(normal_force, (int, float, np.floating, np.integer)):
        return f"normal_force must be a number of N, got {normal_force!r}"
    if not math.isfinite(float(normal_force)):
        return f"normal_force must be finite, got {normal_force!r}"
    if normal_force < 0.0:
        return f"normal_force must be >= 0 N (0 selects the default {default_force:.1f} N), got {float(normal_force)} N"
    return ""


class HandLoad:
    """The loading ramp of one hand. Times in s, forces in N."""

    def __init__(self, hand: str, target_force: float, ramp_time: float, max_force_rate: float):
        self.hand = hand
        self.ramp_time = float(ramp_time)
        self.max_force_rate = float(max_force_rate)
        self.force = 0.0
        self.weight = 0.0
        self.phase = LOADING
        self.target_force = 0.0
        self._force_rate = 0.0
        self._started = False        # the ramp starts on the first advance() after creation
        self._deload_from = (0.0, 0.0)
        self.retarget(target_force)

    def _set_force_goal(self, goal: float) -> None:
        """F_N rate: the whole change over ramp_time, capped by the arm force-rate limit."""
        delta = abs(goal - self.force)
        self._force_rate = min(self.max_force_rate, delta / self.ramp_time) if delta > 0 else 0.0

    def retarget(self, target_force: float) -> None:
        """New normal-force target while loading or loaded."""
        if self.phase in (DELOADING, RELEASED):
            raise ValueError(f"{self.hand} hand is {self.phase}; it cannot be retargeted")
        self.target_force = float(target_force)
        self._set_force_goal(self.target_force)
        if self.phase == LOADED and self.force != self.target_force:
            self.phase = LOADING

    def release(self) -> None:
        """Start deloading: F_N -> 0 at the ramp rate, w follows F_N down to 0."""
        if self.phase in (DELOADING, RELEASED):
            return
        self.phase = DELOADING
        self._deload_from = (self.force, self.weight)
        self._set_force_goal(0.0)

    @property
    def in_contact(self) -> bool:
        return self.phase != RELEASED

    def advance(self, dt: float) -> None:
        """Move the ramps forward by dt >= 0 s."""
        if not self._started:
            self._started = True
            return
        if dt <= 0.0 or self.phase == RELEASED:
            return
        if self.phase == DELOADING:
            self.force = max(0.0, self.force - self._force_rate * dt)
            f0, w0 = self._deload_from
            if f0 > 0.0:
                self.weight = w0 * self.force / f0       # w reaches 0 together with F_N
            else:
                self.weight = max(0.0, self.weight - dt / self.ramp_time)
            if self.force <= 0.0 and self.weight <= 1e-12:
                self.force, self.weight, self.phase = 0.0, 0.0, RELEASED
            return
        step = self._force_rate * dt
        gap = self.target_force - self.force
        self.force = self.target_force if abs(gap) <= step else self.force + step * (1 if gap > 0 else -1)
        self.weight = min(1.0, self.weight + dt / self.ramp_time)
        if self.force == self.target_force and self.weight >= 1.0:
            self.phase = LOADED


def hand_setpoints(loads: dict, manipulation, config) -> dict:
    """{hand: signals.HandSetpoint} of the hand loads (hand -> HandLoad, the hands in contact), with
    the manipulation machine's task weights (config: a MotionConfig)."""
    from escher_core.motion.signals import HandSetpoint
    hands = {}
    for h in names.HANDS:
        load = loads.get(h)
        w = load.weight if load else 0.0
        hands[h] = HandSetpoint(
            hand=h, in_contact=load is not None, phase=load.phase if load else "free",
            normal_force=load.force if load else 0.0, target_force=load.target_force if load else 0.0, weight=w,
            task_weight=manipulation.hand_task_weight(w, config.hand_task_weight_free, config.hand_task_weight_contact))
    return hands

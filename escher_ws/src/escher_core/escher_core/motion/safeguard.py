"""The slip safeguard of thesis 4.3.2: a hand in contact that moves faster than a threshold
(0.1 m/s) has no stable contact, so multi-contact ends on that hand. It can be suspended, e.g. by
the friction estimator for a run that slides the hand on purpose."""
from __future__ import annotations

import math

import numpy as np

from escher_core.motion.codes import MotionCode, Reply


class SlipSafeguard:
    """Per-hand speed monitor with a debounce time (s). Speeds in m/s."""

    def __init__(self, threshold: float, debounce_time: float = 0.0):
        self.threshold = float(threshold)
        self.debounce_time = float(debounce_time)
        self.suspended = False
        self.suspended_by = ""
        self._above_since: dict[str, float] = {}

    def suspend(self, by: str = "") -> None:
        self.suspended, self.suspended_by = True, by
        self._above_since.clear()

    def resume(self) -> None:
        self.suspended, self.suspended_by = False, ""
        self._above_since.clear()

    def clear_timers(self) -> None:
        """Forget how long each hand has been fast (e.g. after a sim time reset)."""
        self._above_since.clear()

    def forget(self, hand: str) -> None:
        self._above_since.pop(hand, None)

    def request(self, suspend, by: str, in_multi_contact: bool, behavior: str) -> Reply:
        """The suspend_slip_safeguard request: True suspends (only in multi_contact), False resumes."""
        if not isinstance(suspend, (bool, np.bool_)):
            return Reply.refused(MotionCode.INVALID_REQUEST, f"suspend must be true or false, got {suspend!r}")
        if not suspend:
            was = self.suspended
            self.resume()
            return Reply.ok("slip safeguard resumed" if was else "slip safeguard was active")
        if not in_multi_contact:
            return Reply.refused(MotionCode.WRONG_BEHAVIOR, (
                f"the slip safeguard is suspended only during multi_contact; behavior is {behavior}"))
        self.suspend(by)
        return Reply.ok("slip safeguard suspended" + (f" by {by}" if by else ""))

    def update(self, t: float, hand: str, speed: float | None) -> str | None:
        """Feed one hand speed at time t; returns the trip reason, or None while the hand is still."""
        if self.suspended or speed is None:
            return None
        if not math.isfinite(speed):
            self._above_since.pop(hand, None)
            return None
        if speed <= self.threshold:
            self._above_since.pop(hand, None)
            return None
        since = self._above_since.setdefault(hand, t)
        if t - since + 1e-12 >= self.debounce_time:
            return (f"slip safeguard: {hand} hand moves at {speed:.3f} m/s > {self.threshold:.3f} m/s "
                    f"(no stable contact); multi-contact ended on the {hand} hand")
        return None

"""One injected fault and its validation (issue 18). Times are sim time (s): a fault is active for
start <= t < start + duration, never by the wall clock.

Kinds:
  silent       the target sensor topic is not published
  frozen       the target publishes the value it had when the fault started (new stamps)
  spike        `magnitude` is added to the target's normal axis: F/T force z (N), IMU specific force z (m/s^2)
  loss         each message of the target is dropped with probability `fraction` (seeded draw)
  box_moved    the box is moved by `magnitude` m along world x (physics; permanent)
  box_removed  the box is taken out of the world (physics; permanent)
Targets: a sensor topic of escher_core.topics (joint_states, the two ankle F/T, the IMU), "sensors"
(all four, e.g. random loss of every sensor message) or "box" (the box faults).
"""
from __future__ import annotations

import dataclasses
import math

from escher_core import topics

SENSOR_KINDS = ("silent", "frozen", "spike", "loss")
BOX_KINDS = ("box_moved", "box_removed")
KINDS = SENSOR_KINDS + BOX_KINDS
# the sensor topics a fault may act on (what the hardware publishes; pelvis/odom is the estimator's)
FAULTED_SENSORS = (topics.JOINT_STATES, topics.LEFT_ANKLE_FT, topics.RIGHT_ANKLE_FT, topics.IMU)
ALL_SENSORS = "sensors"
BOX = "box"
# a spike acts on a normal axis: only the F/T and the IMU have one
SPIKED = (topics.LEFT_ANKLE_FT, topics.RIGHT_ANKLE_FT, topics.IMU)


@dataclasses.dataclass(frozen=True)
class Fault:
    kind: str
    target: str
    start: float              # s, sim time
    duration: float           # s of sim time; 0 = until cleared (box faults are instantaneous and permanent)
    magnitude: float = 0.0    # spike: N or m/s^2; box_moved: m along world x
    fraction: float = 0.0     # loss: probability of dropping each message, (0, 1]
    seed: int = 0             # loss: seed of the draw

    @property
    def topics(self) -> tuple[str, ...]:
        """The sensor topics this fault acts on (none for a box fault)."""
        if self.kind in BOX_KINDS:
            return ()
        return FAULTED_SENSORS if self.target == ALL_SENSORS else (self.target,)

    def active(self, t: float) -> bool:
        """True at sim time `t` (s) within [start, start + duration) (duration 0: from start on)."""
        return t >= self.start - 1e-12 and (self.duration == 0 or t < self.start + self.duration - 1e-12)


def check_fault(kind: str, target: str, start: float, duration: float, magnitude: float = 0.0,
                fraction: float = 0.0, seed: int = 0) -> Fault:
    """A Fault, or ValueError naming the field that is wrong and what is accepted."""
    if kind not in KINDS:
        raise ValueError(f"fault kind {kind!r} is not accepted; accepted: {', '.join(KINDS)}")
    for name, value in (("start", start), ("duration", duration), ("magnitude", magnitude), ("fraction", fraction)):
        if not math.isfinite(value):
            raise ValueError(f"fault {name} must be finite, got {value}")
    if start < 0 or duration < 0:
        raise ValueError(f"fault start and duration are s of sim time >= 0, got start={start} duration={duration}")
    if kind in BOX_KINDS:
        if target != BOX:
            raise ValueError(f"a {kind} fault targets {BOX!r}, got {target!r}")
        if kind == "box_moved" and not (0 < abs(magnitude) <= 1.0):
            raise ValueError(f"box_moved needs a magnitude (m along world x) with 0 < |magnitude| <= 1, got {magnitude}")
        return Fault(kind, target, float(start), 0.0, float(magnitude))
    accepted = (*FAULTED_SENSORS, ALL_SENSORS)
    if target not in accepted:
        raise ValueError(f"a {kind} fault targets a sensor topic; got {target!r}, accepted: {', '.join(accepted)}")
    if kind == "spike":
        if target not in SPIKED:
            raise ValueError(f"a spike targets an F/T or the IMU (a normal axis); got {target!r}, "
                             f"accepted: {', '.join(SPIKED)}")
        if magnitude == 0:
            raise ValueError("a spike needs a magnitude != 0 (N on F/T force z, m/s^2 on IMU specific force z)")
    if kind == "loss" and not 0 < fraction <= 1:
        raise ValueError(f"a loss fault needs 0 < fraction <= 1 (the share of messages dropped), got {fraction}")
    return Fault(kind, target, float(start), float(duration), float(magnitude), float(fraction), int(seed))

"""The motion manager's view of the robot: the last usable state estimate and the stable-stand
and still-hand checks on it (thesis 3.2.1, 4.3.2), against the support region
(escher_core.motion.region). World frame, m, rad, m/s, s."""
from __future__ import annotations

import math

import numpy as np

from escher_core.model.names import HANDS
from escher_core.motion.codes import MotionCode
from escher_core.motion.signals import MotionInputs
from escher_core.rotations import tilt_angle


def _xy(value) -> np.ndarray | None:
    if value is None:
        return None
    a = np.asarray(value, dtype=float).reshape(-1)
    if a.size < 2 or not np.all(np.isfinite(a[:2])):
        return None
    return a[:2].copy()


class StateEstimate:
    """The last complete estimate (DCM, CoM, contact frames, base tilt) and the last complete set
    of palm speeds, each with the sim time it came at."""

    def __init__(self, state_timeout: float):
        self.state_timeout = state_timeout
        self.t: float | None = None          # s, stamp of the DCM / CoM / contact frames / tilt
        self.speed_t: float | None = None    # s, stamp of the palm speeds
        self.dcm: np.ndarray | None = None
        self.com: np.ndarray | None = None
        self.frames: dict | None = None      # {contact: (position (3,), rotation (3, 3))}, checked when used
        self.hand_speeds: dict[str, float] = {}
        self.tilt: float | None = None

    def fresh(self, stamp: float | None, now: float | None) -> bool:
        return stamp is not None and now is not None and now - stamp <= self.state_timeout

    def ingest(self, t: float, inputs: MotionInputs | None) -> None:
        """Keep what is complete and finite in `inputs` (sim time t, s)."""
        if inputs is None:
            return
        dcm, com = _xy(inputs.dcm), _xy(inputs.com)
        frames = inputs.contact_frames if isinstance(inputs.contact_frames, dict) else None
        tilt = None
        if inputs.base_orientation is not None:
            try:
                tilt = tilt_angle(inputs.base_orientation)
            except (ValueError, TypeError):
                tilt = None
        if dcm is not None and com is not None and frames and tilt is not None:
            self.dcm, self.com, self.frames, self.tilt, self.t = dcm, com, frames, tilt, t
        speeds = {}
        for h, s in (inputs.hand_speeds or {}).items():
            if h in HANDS and s is not None and math.isfinite(float(s)) and float(s) >= 0.0:
                speeds[h] = float(s)
        if all(h in speeds for h in HANDS):
            self.hand_speeds, self.speed_t = speeds, t

    def stable(self, now: float, region, margin: float, tilt_limit: float,
               stood: float | None = None, min_stand_time: float = 0.0) -> tuple[MotionCode, str]:
        """The stable-stand condition of 3.2.1: (OK, "") or (code, why not). The DCM and the CoM's
        ground projection at least `margin` m inside the support region (a SupportTracker), the
        base tilt within tilt_limit rad; `stood`: s in the current behavior, checked against
        min_stand_time when given."""
        if not self.fresh(self.t, now):
            return MotionCode.NO_STATE_ESTIMATE, (f"no state estimate (DCM, CoM, contact frames, base orientation) "
                                                  f"newer than {self.state_timeout:.2f} s")
        for what, point in (("DCM", self.dcm), ("CoM", self.com)):
            d = region.distance(point)
            if d is None:
                return MotionCode.NO_STATE_ESTIMATE, f"no support region yet ({region.message})"
            if d == -math.inf:
                return MotionCode.NOT_STABLE, f"the robot is not stable: {region.message}"
            if d < margin:
                return MotionCode.NOT_STABLE, (f"the robot is not stable: {what} is {d:+.3f} m from the support "
                                               f"region edge (needs >= {margin:.3f} m inside)")
        if self.tilt > tilt_limit:
            return MotionCode.NOT_STABLE, f"the robot is not stable: base tilt {self.tilt:.3f} rad > {tilt_limit:.3f} rad"
        if stood is not None and stood + 1e-9 < min_stand_time:
            return MotionCode.NOT_STABLE, (f"the robot has stood for {stood:.2f} s; a stable stand of "
                                           f"{min_stand_time:.2f} s is needed first")
        return MotionCode.OK, ""

    def hand_still(self, now: float, hand: str, threshold: float) -> tuple[MotionCode, str]:
        """Whether `hand` is still enough to signal its contact (4.3.2): (OK, "") or (code, why not)."""
        if not self.fresh(self.speed_t, now):
            return MotionCode.NO_STATE_ESTIMATE, (f"no hand velocity newer than {self.state_timeout:.2f} s: "
                                                  f"the slip safeguard could not watch {hand}")
        s = self.hand_speeds[hand]
        if s > threshold:
            return MotionCode.HAND_MOVING, (f"{hand} moves at {s:.3f} m/s (> {threshold:.3f} m/s): hold it still "
                                            "on the surface before signalling contact")
        return MotionCode.OK, ""

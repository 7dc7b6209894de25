"""Fall detection, the stable-stand check and the CoM report of the motion manager (the DCM:
escher_core.dcm; the base tilt: escher_core.rotations.tilt_angle; the support region they are
checked against: escher_core.motion.region).

Everything is in the world frame, m and rad.
"""
from __future__ import annotations

import math

from escher_core.motion.codes import MotionCode, MotionEvent
from escher_core.support.polygon import ConvexPolygon, convex_hull, signed_distance

__all__ = ["BalanceWatch", "ComWatch", "ConvexPolygon", "FallDetector", "convex_hull", "signed_distance"]


class FallDetector:
    """Fall when the DCM leaves the support region by more than `margin` m, or the base tilts past
    `tilt_limit` rad, for at least `debounce_time` s."""

    def __init__(self, margin: float, tilt_limit: float, debounce_time: float = 0.0):
        self.margin = float(margin)
        self.tilt_limit = float(tilt_limit)
        self.debounce_time = float(debounce_time)
        self._since: float | None = None

    def reset(self) -> None:
        self._since = None

    def condition(self, dcm_distance: float | None, tilt: float | None) -> str | None:
        """The fall condition now (reason) or None."""
        if tilt is not None and tilt > self.tilt_limit:
            return f"base tilt {tilt:.3f} rad > limit {self.tilt_limit:.3f} rad"
        if dcm_distance == -math.inf:
            return "the contacts hold no static equilibrium (empty support region)"
        if dcm_distance is not None and dcm_distance < -self.margin:
            return (f"DCM {-dcm_distance:.3f} m outside the support region "
                    f"(margin {self.margin:.3f} m)")
        return None

    def update(self, t: float, dcm_distance: float | None, tilt: float | None) -> str | None:
        """Returns the fall reason once the condition has held for debounce_time, else None."""
        reason = self.condition(dcm_distance, tilt)
        if reason is None:
            self._since = None
            return None
        if self._since is None:
            self._since = t
        if t - self._since + 1e-12 >= self.debounce_time:
            return f"fall detected: {reason}"
        return None


class ComWatch:
    """Reports the CoM's ground projection leaving the support region by more than `margin` m
    (once per excursion, on the tick it is seen: no debounce) and coming back inside it."""

    def __init__(self, margin: float):
        self.margin = float(margin)
        self.outside = False

    def reset(self) -> None:
        self.outside = False

    def update(self, distance: float | None) -> MotionEvent | None:
        """Feed the CoM's signed distance (m, > 0 inside; None unknown); the event of a change."""
        if distance is None:
            return None
        if not self.outside and distance < -self.margin:
            self.outside = True
            where = ("the contacts hold no static equilibrium" if distance == -math.inf else
                     f"{-distance:.3f} m outside the support region (margin {self.margin:.3f} m)")
            return MotionEvent(MotionCode.COM_OUTSIDE_SUPPORT,
                               f"CoM ground projection {where}: it cannot be held there statically")
        if self.outside and distance >= 0.0:
            self.outside = False
            return MotionEvent(MotionCode.COM_INSIDE_SUPPORT, "CoM ground projection back inside the support region")
        return None


class BalanceWatch:
    """Fall detection (the DCM) and the CoM report of each fresh state estimate, both against the
    support region (a SupportTracker), with the margins of the motion manager's parameters."""

    def __init__(self, config):
        self.fall = FallDetector(config.fall_dcm_margin, config.fall_tilt_limit, config.fall_debounce_time)
        self.com = ComWatch(config.com_outside_margin)

    def reset(self) -> None:
        self.fall.reset()
        self.com.reset()

    def update(self, t: float, region, estimate) -> tuple[MotionEvent | None, str | None]:
        """(the CoM's event or None, the fall reason or None) of the estimate at sim time t (s)."""
        return (self.com.update(region.distance(estimate.com)),
                self.fall.update(t, region.distance(estimate.dcm), estimate.tilt))

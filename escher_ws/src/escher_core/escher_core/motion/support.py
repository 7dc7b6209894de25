"""Support polygon for fall detection and the stable-stand check (the DCM: escher_core.dcm; the
base tilt: escher_core.rotations.tilt_angle).

Everything is in the world frame, m and rad. The support polygon is the convex hull of the contact
points' ground projections (feet corners, plus the palms in contact during multi-contact).
"""
from __future__ import annotations

import numpy as np


def convex_hull(points) -> np.ndarray:
    """Convex hull (k, 2), counter-clockwise, of (n, 2) points (Andrew's monotone chain)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    if not np.all(np.isfinite(pts)):
        raise ValueError("support points must be finite")
    uniq = sorted(set(map(tuple, pts.tolist())))
    if len(uniq) < 3:
        return np.array(uniq, dtype=float).reshape(-1, 2)

    def turn(o, a, b):
        """Orientation of the 2-D triangle o, a, b (> 0 counter-clockwise): the hull's predicate."""
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in uniq:
        while len(lower) >= 2 and turn(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(uniq):
        while len(upper) >= 2 and turn(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1], dtype=float)


def _segment_distance(p, a, b) -> float:
    ab = b - a
    den = float(ab @ ab)
    s = 0.0 if den == 0.0 else min(max(float((p - a) @ ab) / den, 0.0), 1.0)
    return float(np.linalg.norm(p - (a + s * ab)))


def signed_distance(point, hull) -> float:
    """Distance (m) of a 2-D point to a CCW convex polygon: > 0 inside, < 0 outside."""
    p = np.asarray(point, dtype=float).reshape(2)
    h = np.asarray(hull, dtype=float).reshape(-1, 2)
    if h.shape[0] == 0:
        raise ValueError("empty support polygon")
    if h.shape[0] < 3:
        return -min(_segment_distance(p, h[i], h[(i + 1) % len(h)]) for i in range(len(h)))
    inside = True
    for i in range(len(h)):
        a, b = h[i], h[(i + 1) % len(h)]
        if (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) < 0:
            inside = False
            break
    d = min(_segment_distance(p, h[i], h[(i + 1) % len(h)]) for i in range(len(h)))
    return d if inside else -d


class FallDetector:
    """Fall when the DCM leaves the support polygon by more than `margin` m, or the base tilts past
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
        if dcm_distance is not None and dcm_distance < -self.margin:
            return (f"DCM {-dcm_distance:.3f} m outside the support polygon "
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

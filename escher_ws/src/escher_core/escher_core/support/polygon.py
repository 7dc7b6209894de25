"""Convex polygons in the ground plane (m): hull, area, Minkowski sum, point distance.

One piece of code for the support region here and the motion manager's checks against it
(escher_core.motion.support re-exports the hull and the distances).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["ConvexPolygon", "clip_halfplane", "convex_hull", "minkowski_sum", "polygon_area",
           "signed_distance"]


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


class ConvexPolygon:
    """A counter-clockwise convex polygon (k, 2) in the ground plane (m), its edges precomputed
    once, so that a point's signed distance is cheap (the motion manager's per-tick checks: plain
    floats, 2.5 us for 8 vertices here against 19 us with numpy's per-call overhead)."""

    def __init__(self, vertices):
        v = np.asarray(vertices, dtype=float).reshape(-1, 2)
        if v.shape[0] == 0:
            raise ValueError("empty support polygon")
        self.vertices = v
        self._edges = []               # (a_x, a_y, e_x, e_y, 1 / |e|^2): vertex a, edge e to the next
        for (ax, ay), (bx, by) in zip(v.tolist(), np.roll(v, -1, axis=0).tolist()):
            ex, ey = bx - ax, by - ay
            len2 = ex * ex + ey * ey
            self._edges.append((ax, ay, ex, ey, 1.0 / len2 if len2 > 0.0 else 0.0))

    def signed_distance(self, point) -> float:
        """Distance (m) of a 2-D point (x, y[, ...]) to the polygon's boundary: > 0 inside, < 0
        outside (a point or a segment has no inside)."""
        px, py = float(point[0]), float(point[1])
        best, inside = math.inf, len(self._edges) >= 3
        for ax, ay, ex, ey, inv in self._edges:
            dx, dy = px - ax, py - ay
            if ex * dy - ey * dx < 0.0:
                inside = False
            s = (dx * ex + dy * ey) * inv
            s = 0.0 if s < 0.0 else 1.0 if s > 1.0 else s
            gx, gy = dx - s * ex, dy - s * ey
            d2 = gx * gx + gy * gy
            if d2 < best:
                best = d2
        d = math.sqrt(best)
        return d if inside else -d


def signed_distance(self, point) -> float:
        """Distance (m) of a 2-D point (x, y[, ...]) to the polygon's boundary: > 0 inside, < 0
        outside (a point or a segment has no inside)."""
        p = np.asarray(point, dtype=float).reshape(-1)[:2]
        ap = p - self.vertices
        e = self._edge
        s = np.clip(np.einsum("ij,ij->i", ap, e) * self._inv_len2, 0.0, 1.0)
        gap = ap - s[:, None] * e
        d = float(np.sqrt(np.einsum("ij,ij->i", gap, gap).min()))
        if len(self.vertices) < 3:
            return -d
        inside = bool(np.all(e[:, 0] * ap[:, 1] - e[:, 1] * ap[:, 0] >= 0.0))
        return d if inside else -d


def signed_distance(point, hull) -> float:
    """Distance (m) of a 2-D point to a CCW convex polygon: > 0 inside, < 0 outside."""
    return ConvexPolygon(hull).signed_distance(point)



def polygon_area(vertices) -> float:
    """Area (m^2) of a simple polygon (k, 2), counter-clockwise positive (shoelace formula)."""
    v = np.asarray(vertices, dtype=float).reshape(-1, 2)
    if len(v) < 3:
        return 0.0
    x, y = v[:, 0], v[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def minkowski_sum(*polygons) -> np.ndarray:
    """Convex hull (k, 2), CCW, of the Minkowski sum of convex point sets (each (n_i, 2))."""
    total = np.zeros((1, 2))
    for p in polygons:
        p = np.asarray(p, dtype=float).reshape(-1, 2)
        if len(p) == 0:
            raise ValueError("Minkowski sum of an empty point set")
        total = convex_hull((total[:, None, :] + p[None, :, :]).reshape(-1, 2))
    return total


def clip_halfplane(vertices, normal, offset: float) -> np.ndarray:
    """The part (k, 2) of a convex CCW polygon where normal . x >= offset (Sutherland-Hodgman)."""
    v = np.asarray(vertices, dtype=float).reshape(-1, 2)
    n = np.asarray(normal, dtype=float).reshape(2)
    out = []
    for i in range(len(v)):
        a, b = v[i], v[(i + 1) % len(v)]
        da, db = float(n @ a) - offset, float(n @ b) - offset
        if da >= 0:
            out.append(a)
        if da * db < 0:
            out.append(a + (b - a) * (da / (da - db)))
    return np.array(out).reshape(-1, 2)

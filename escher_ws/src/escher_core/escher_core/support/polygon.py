"""Convex polygons in the ground plane (m): area, Minkowski sum, point distance.

The hull and the signed distance are the motion manager's (escher_core.motion.support), so one
piece of code serves the support polygon and the support region.
"""
from __future__ import annotations

import numpy as np

from escher_core.motion.support import convex_hull, signed_distance

__all__ = ["clip_halfplane", "convex_hull", "minkowski_sum", "polygon_area", "signed_distance"]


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

"""The static-equilibrium CoM region by iterative projection (Bretl and Lall 2008, Alg. 1).

The region is the projection on the ground plane of the equilibrium polytope of
escher_core.support.equilibrium. Each LP in a direction d gives a boundary point v (the support
point) and a supporting line d . x = d . v. The points found so far span an inner polygon (every
vertex statically feasible: the LP found its contact forces), the lines bound an outer polygon;
their difference is a set of triangles, one per inner edge. The edge with the largest triangle is
refined by an LP along its outward normal, until the outer area exceeds the inner one by at most
`rel_tol` of it (default 0.1 %): the true area then lies in [area_m2, outer_area_m2].
"""
from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from escher_core.support.contacts import SupportContact
from escher_core.support.equilibrium import GRAVITY, EquilibriumLP
from escher_core.support.polygon import polygon_area

METHOD = "iterative projection (Bretl and Lall 2008), HiGHS LP per direction"
REL_TOL = 1e-3          # outer - inner area <= REL_TOL * inner area
_EDGE_EPS = 1e-9        # m: an LP no further out than this along an edge normal closes the edge


@dataclass
class SupportRegion:
    """A static-equilibrium CoM region: a convex polygon in the ground plane (world x-y, m).

    status: "ok", "infeasible" (no CoM in static equilibrium: empty region) or "unbounded".
    vertices (k, 2) counter-clockwise (k = 0 when infeasible or unbounded; 1 or 2 for a point or
    a segment); area_m2 the inner polygon's area, outer_area_m2 the bound it is within."""

    status: str
    vertices: np.ndarray
    area_m2: float
    outer_area_m2: float
    n_lp: int
    solve_time_ms: float
    pyramid: str
    rel_tol: float
    method: str = METHOD
    message: str = ""
    contacts: tuple = field(default=(), repr=False)

    @property
    def feasible(self) -> bool:
        return self.status == "ok"

    def summary(self) -> dict:
        """The JSON form: area_m2, vertices [[x, y], ...] CCW, method, solve_time_ms, ..."""
        bounded = self.status != "unbounded"
        return {"status": self.status, "area_m2": self.area_m2 if bounded else None,
                "outer_area_m2": self.outer_area_m2 if bounded else None,
                "vertices": self.vertices.tolist(), "method": self.method,
                "friction_pyramid": self.pyramid, "area_rel_tol": self.rel_tol,
                "n_lp": self.n_lp, "solve_time_ms": self.solve_time_ms, "message": self.message}


def _gap(v0, d0, v1, d1) -> float:
    """Area (m^2) between the inner edge v0-v1 and the corner where the support lines through v0
    (normal d0) and v1 (normal d1) meet; 0 for a point edge or parallel lines. Plain floats: this
    runs once per LP."""
    ex, ey = v1[0] - v0[0], v1[1] - v0[1]
    det = d0[0] * d1[1] - d0[1] * d1[0]
    if ex * ex + ey * ey < 1e-24 or abs(det) < 1e-12:
        return 0.0
    h0 = d0[0] * v0[0] + d0[1] * v0[1]
    h1 = d1[0] * v1[0] + d1[1] * v1[1]
    kx = (h0 * d1[1] - h1 * d0[1]) / det - v0[0]
    ky = (d0[0] * h1 - d1[0] * h0) / det - v0[1]
    return 0.5 * abs(kx * ey - ky * ex)


def _triangle(a, b, c) -> float:
    """Signed area (m^2) of the triangle a, b, c (> 0 counter-clockwise)."""
    return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))


def _result(status, lp, pyramid, rel_tol, t0, verts=np.zeros((0, 2)), area=0.0, outer=0.0, msg=""):
    return SupportRegion(status, verts, area, outer, lp.n_lp, 1e3 * (time.perf_counter() - t0),
                         pyramid, rel_tol, message=msg, contacts=lp.contacts)


def _dedupe(points: np.ndarray) -> np.ndarray:
    keep = [p for i, p in enumerate(points)
            if np.linalg.norm(p - points[(i + 1) % len(points)]) > 1e-9 or len(points) == 1]
    return np.array(keep if keep else points[:1]).reshape(-1, 2)


def project_lp(lp: EquilibriumLP, rel_tol: float = REL_TOL, max_lp: int = 400) -> SupportRegion:
    """The CoM region of an EquilibriumLP (iterative projection, see the module docstring)."""
    if not (math.isfinite(rel_tol) and rel_tol > 0):
        raise ValueError(f"rel_tol must be a finite number > 0, got {rel_tol!r}")
    t0 = time.perf_counter()
    angles = [0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0]    # positively spanning
    dirs, pts = [], []
    for a in angles:
        d = (math.cos(a), math.sin(a))
        status, p = lp.support(d)
        if status == lp.INFEASIBLE:
            return _result("infeasible", lp, lp.pyramid, rel_tol, t0,
                           msg="no static equilibrium: no CoM position can be held by these contacts "
                               "(empty region)")
        if status == lp.UNBOUNDED:
            return _result("unbounded", lp, lp.pyramid, rel_tol, t0,
                           msg=f"the region is unbounded along direction ({d[0]:.3f}, {d[1]:.3f})")
        dirs.append(d)
        pts.append((float(p[0]), float(p[1])))
    gaps = [_gap(pts[i], dirs[i], pts[(i + 1) % 3], dirs[(i + 1) % 3]) for i in range(3)]
    inner = _triangle(*pts)
    total = sum(gaps)
    while total > rel_tol * inner and total >= 1e-12 and lp.n_lp < max_lp:
        i = max(range(len(gaps)), key=gaps.__getitem__)
        j = (i + 1) % len(pts)
        ex, ey = pts[j][0] - pts[i][0], pts[j][1] - pts[i][1]
        norm = math.hypot(ex, ey)
        n = (ey / norm, -ex / norm)                            # outward normal of a CCW edge
        status, w = lp.support(n)
        if status != lp.OPTIMAL:       # cannot happen once three directions were bounded
            raise RuntimeError(f"support LP became {status} during refinement")
        w = (float(w[0]), float(w[1]))
        if n[0] * (w[0] - pts[i][0]) + n[1] * (w[1] - pts[i][1]) <= _EDGE_EPS:
            total -= gaps[i]
            gaps[i] = 0.0              # the edge lies on the region's boundary
            continue
        inner += _triangle(pts[i], w, pts[j])
        pts.insert(i + 1, w)           # between pts[i] and pts[j] (appended when j == 0)
        dirs.insert(i + 1, n)
        k = (i + 2) % len(pts)
        new = [_gap(pts[i], dirs[i], w, n), _gap(w, n, pts[k], dirs[k])]
        total += sum(new) - gaps[i]
        gaps[i:i + 1] = new
    total = sum(gaps)
    inner = polygon_area(np.array(pts))
    verts = _dedupe(np.array(pts))
    msg = "" if total <= rel_tol * inner or total < 1e-12 else \
        f"stopped after {lp.n_lp} LPs with the outer bound {total:.3g} m^2 above the area"
    return _result("ok", lp, lp.pyramid, rel_tol, t0, verts, inner, inner + total, msg)


def support_region(contacts: Sequence[SupportContact], mass: float, pyramid: str = "inner",
                   rel_tol: float = REL_TOL, gravity: float = GRAVITY) -> SupportRegion:
    """The static-equilibrium CoM region of `contacts` for a robot of `mass` kg.

    pyramid: "inner" (the controller's friction pyramid) or "outer" (|f_x|, |f_y| <= mu f_n).
    rel_tol: area tolerance, relative (the true area is within [area, area * (1 + rel_tol)]).
    gravity: m/s^2 along -z of the world."""
    t0 = time.perf_counter()
    region = project_lp(EquilibriumLP(contacts, mass, pyramid, gravity), rel_tol)
    region.solve_time_ms = 1e3 * (time.perf_counter() - t0)
    return region

"""The thesis's own construction of the support region (5.5, eq. 5.8 and 5.9, Fig. 5.13, 5.14).

The thesis takes the feet's polygon P and moves the CoM beyond its edge by the moment the hand's
force makes about that edge, eq. 5.8:

    r_E F = m g r_C

- the normal force F_N of a hand on a vertical surface (normal n horizontal, at height z_E) moves
  the CoM against n by s_N = F_N z_E / (m g) (eq. 5.8 with the normal force);
- the tangential force F_T = mu F_N, orthogonal to the line from the pivot B (the feet's edge
  towards the hand along the wall's horizontal direction t) to the hand E in the (t, z) plane,
  moves it along t by eq. 5.9:

    x_C = mu F_N (x_E cos(theta) + z_E sin(theta)) / (m g),   theta = atan2(z_E, x_E)

  (x_E, z_E: E relative to B along t and up; x_E cos + z_E sin = |BE|).

Both need F_N <= the hand's limit and F_T <= mu F_N, so the reachable shifts form the triangle
{a s_N (-n) + b x_C t : 0 <= b <= a <= 1}, and the region is P (+) that triangle (Minkowski sum).
The construction ignores what the exact LP keeps: the feet's friction and yaw moment (they must
hold the hand's push), the shift backwards along -t, the force's vertical part, and the
direction-dependent pyramid.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from escher_core.support.contacts import SupportContact, check_mass
from escher_core.support.equilibrium import GRAVITY
from escher_core.support.polygon import convex_hull, minkowski_sum, polygon_area

VERTICAL_SURFACE_TOL = math.radians(1.0)   # rad: the hand normal's largest tilt from horizontal


@dataclass(frozen=True)
class ThesisRegion:
    """The thesis construction's polygons (k, 2) CCW, m, and the quantities of eq. 5.8, 5.9."""

    feet: np.ndarray          # P, Fig. 5.1 b
    normal_only: np.ndarray   # P shifted by the normal force's moment (blue region of Fig. 5.14)
    full: np.ndarray          # plus the tangential shift of eq. 5.9 (red region)
    s_n: float                # m, eq. 5.8 with F_N
    x_c: float                # m, eq. 5.9
    theta: float              # rad, eq. 5.9
    pivot: np.ndarray         # B (3,), m

    def areas(self) -> dict[str, float]:
        return {k: polygon_area(getattr(self, k)) for k in ("feet", "normal_only", "full")}


def feet_polygon(feet: Sequence[SupportContact]) -> np.ndarray:
    """The feet's support polygon (Fig. 5.1 b): the hull of their corners' ground projections."""
    if not feet:
        raise ValueError("the thesis construction needs at least one foot contact")
    return convex_hull(np.vstack([c.points()[:, :2] for c in feet]))


def contact_hull(contacts: Sequence[SupportContact]) -> np.ndarray:
    """The hull of every contact's ground projection: the thesis's Fig. 5.1 a, which its caption
    says tangential hand forces at infinite friction reach (Fig. 5.1 d)."""
    return convex_hull(np.vstack([c.points()[:, :2] for c in contacts]))


def thesis_region(feet: Sequence[SupportContact], hand: SupportContact, mass: float,
                  gravity: float = GRAVITY) -> ThesisRegion:
    """The eq. 5.8 / 5.9 construction for the feet and one hand on a vertical surface.

    hand.max_normal_force is eq. 5.9's F_N (N, required); hand.mu its mu_s; mass in kg."""
    weight = check_mass(mass) * float(gravity)
    if hand.max_normal_force is None:
        raise ValueError(f"the thesis construction needs the hand's normal force: contact "
                         f"{hand.name!r} has max_normal_force null")
    n = hand.normal
    if abs(n[2]) > math.sin(VERTICAL_SURFACE_TOL):
        raise ValueError(f"the thesis construction (eq. 5.8, 5.9) is for a hand on a vertical "
                         f"surface; contact {hand.name!r} has its normal "
                         f"{math.degrees(math.asin(min(1.0, abs(n[2])))):.1f} deg from horizontal")
    p = feet_polygon(feet)
    f_n = hand.max_normal_force
    e = hand.position
    n_h = n[:2] / np.linalg.norm(n[:2])
    t = np.array([-n_h[1], n_h[0]])                 # the wall's horizontal direction
    if float(t @ (e[:2] - p.mean(axis=0))) < 0:     # towards the hand, as in Fig. 5.13
        t = -t
    b_xy = p[int(np.argmax(p @ t))]                 # pivot B on the feet's edge along t
    pivot = np.array([b_xy[0], b_xy[1], 0.0])
    x_e = float(t @ (e[:2] - b_xy))
    z_e = float(e[2] - pivot[2])
    s_n = f_n * z_e / weight                                      # eq. 5.8, normal force
    theta = math.atan2(z_e, x_e)
    x_c = hand.mu * f_n * (x_e * math.cos(theta) + z_e * math.sin(theta)) / weight   # eq. 5.9
    shift_n, shift_t = -s_n * n_h, x_c * t
    normal_only = minkowski_sum(p, np.array([[0.0, 0.0], shift_n]))
    full = minkowski_sum(p, np.array([[0.0, 0.0], shift_n, shift_n + shift_t]))
    return ThesisRegion(p, normal_only, full, s_n, x_c, theta, pivot)

"""The thesis's support-region figures beside its own construction and the exact regions.

Each row compares two regions, as the thesis's percentages do (Fig. 5.1: against the feet-only
polygon; Fig. 5.14: the full region against the normal-only one, and between friction values).
Columns: the thesis's figure, the thesis method (escher_core.support.thesis, eq. 5.8 / 5.9), and
the exact region (iterative projection) with the inner pyramid (the controller's) and the outer
one; the cone the thesis reasons with lies between the two pyramids.
"""
from __future__ import annotations

import numpy as np

from escher_core.support.cases import HAND_FORCE, assumptions, escher_mass, feet_contacts, \
    fig_5_14_contacts
from escher_core.support.contacts import normal_only
from escher_core.support.polygon import clip_halfplane, polygon_area
from escher_core.support.projection import REL_TOL, support_region
from escher_core.support.thesis import contact_hull, thesis_region

PYRAMIDS_SHOWN = ("inner", "outer")
INFINITE_MU_PROBE = (1.0, 2.0, 5.0)    # mu values that show the exact region has no bound at inf


def _region(contacts, pyramid: str):
    r = support_region(contacts, escher_mass(), pyramid)
    if r.status != "ok":
        raise RuntimeError(f"thesis case has no bounded region ({r.status}): {r.message}")
    return r


def _exact(contacts, pyramid: str) -> float:
    return _region(contacts, pyramid).area_m2


def _where(full, normal, toe: float, heel: float) -> tuple[float, float, float]:
    """How the gain of `full` over `normal` (vertices, m) splits: past the toes (x > toe), past
    the heels (x < heel), and between (m^2)."""
    def parts(v):
        ahead = polygon_area(clip_halfplane(v, (1.0, 0.0), toe))
        behind = polygon_area(clip_halfplane(v, (-1.0, 0.0), -heel))
        return np.array([ahead, behind, polygon_area(v) - ahead - behind])
    return tuple(float(x) for x in parts(full) - parts(normal))


def _percent(a: float, b: float) -> float:
    return 100.0 * (a / b - 1.0)


def _row(case, comparison, thesis_percent, thesis_text, method_areas, exact_areas, note):
    row = {"case": case, "comparison": comparison, "thesis_percent": thesis_percent,
           "thesis_text": thesis_text,
           "thesis_method_percent": None if method_areas is None else _percent(*method_areas),
           "thesis_method_areas_m2": method_areas, "note": note}
    for p in PYRAMIDS_SHOWN:
        a = exact_areas.get(p)
        row[f"exact_{p}_percent"] = None if a is None else _percent(*a)
        row[f"exact_{p}_areas_m2"] = a
    return row


def thesis_table() -> dict:
    """Rows for Fig. 5.1 b, c, d and Fig. 5.14 at mu 0.2, 0.481, 0.5 (150 N), with the
    assumptions the thesis leaves open."""
    m = escher_mass()
    feet = feet_contacts()
    th = {mu: thesis_region(feet, fig_5_14_contacts(mu)[-1], m) for mu in (0.2, 0.481, 0.5)}
    a_feet = polygon_area(th[0.2].feet)
    a_normal = polygon_area(th[0.2].normal_only)
    a_full = {mu: polygon_area(t.full) for mu, t in th.items()}
    ex = {p: {"feet": _exact(feet, p), "normal": _exact(normal_only(fig_5_14_contacts(0.2)), p),
              **{mu: _exact(fig_5_14_contacts(mu), p) for mu in (0.2, 0.481, 0.5)}}
          for p in PYRAMIDS_SHOWN}
    probe = {mu: _exact(fig_5_14_contacts(mu), "inner") for mu in INFINITE_MU_PROBE}
    wide_feet = _exact(normal_only(fig_5_14_contacts(0.2, foot_mu=10.0)), "inner")
    toe = max(c.points()[:, 0].max() for c in feet)
    heel = min(c.points()[:, 0].min() for c in feet)
    normal_v = _region(normal_only(fig_5_14_contacts(0.2)), "inner").vertices
    split = {mu: _where(_region(fig_5_14_contacts(mu), "inner").vertices, normal_v, toe, heel)
             for mu in (0.2, 0.5)}
    rows = [
        _row("5.1 b", "feet only (reference)", 0.0, "the reference polygon", (a_feet, a_feet),
             {p: (ex[p]["feet"], a_feet) for p in PYRAMIDS_SHOWN},
             "the exact feet-only region is the feet's support polygon (0 % is the exact area "
             "against the polygon's)"),
        _row("5.1 c", "hand normal force only vs feet only", 42.0, "+42 %",
             (a_normal, a_feet), {p: (ex[p]["normal"], ex[p]["feet"]) for p in PYRAMIDS_SHOWN},
             f"the thesis method moves the whole feet polygon {th[0.2].s_n:.3f} m towards the wall "
             "(eq. 5.8 with F_N); the exact region is smaller: the hand's push must be held by the "
             "feet's friction and, acting 0.4 m in front of the toes, it twists the robot (a yaw "
             "moment the feet's friction must hold too), so the full shift is reachable only near "
             f"the toes; with feet mu 10 instead of 0.8 the exact gain is "
             f"{_percent(wide_feet, ex['inner']['feet']):+.0f} % (inner)"),
        _row("5.1 d", "hand normal + tangential (mu = inf) vs feet only", 91.0, "+91 %",
             (polygon_area(contact_hull(fig_5_14_contacts(1.0))), a_feet), {},
             "exact: unbounded at mu = inf (the wall's friction can press the robot onto its feet "
             "without limit, so the feet's friction and the moment grow without limit); inner "
             "pyramid at finite mu: " + ", ".join(f"mu {mu:g}: {_percent(a, ex['inner']['feet']):+.0f} %"
                                                   for mu, a in probe.items())
             + ". The thesis method here is the hull of feet and hand (the caption's region a)"),
        _row("5.14 a", "mu 0.2, 150 N: full vs normal-only", 17.0, "+17 %",
             (a_full[0.2], a_normal), {p: (ex[p][0.2], ex[p]["normal"]) for p in PYRAMIDS_SHOWN},
             f"eq. 5.9 gives x_C = {th[0.2].x_c:.3f} m past the toes and puts all the gain "
             "there; of the exact (inner) gain over the normal-only region, "
             "{:.4f} m^2 lies past the toes, {:.4f} m^2 past the heels and {:.4f} m^2 beside the "
             "feet (the hand's friction along x and z also holds the robot leaning back, and "
             "carries part of the weight)".format(*split[0.2])),
        _row("5.14 b", "full region, mu 0.5 vs mu 0.2", 33.0, "about +33 %",
             (a_full[0.5], a_full[0.2]), {p: (ex[p][0.5], ex[p][0.2]) for p in PYRAMIDS_SHOWN},
             "the construction grows linearly in mu (x_C of eq. 5.9) on one edge only; the exact "
             "region grows on every edge the hand's friction can move: at mu 0.5 its gain over "
             "the normal-only region is {:.4f} m^2 past the toes, {:.4f} m^2 past the heels, "
             "{:.4f} m^2 beside".format(*split[0.5])),
        _row("5.14 (mu 0.481)", "full region, mu 0.481 vs mu 0.2", 32.0, "about +32 %",
             (a_full[0.481], a_full[0.2]), {p: (ex[p][0.481], ex[p][0.2]) for p in PYRAMIDS_SHOWN},
             "the estimate of the thesis's ESCHER simulation (0.481) against the default 0.2"),
        _row("5.14 (mu 0.481 vs 0.5)", "full region, mu 0.481 vs mu 0.5", -1.0,
             "less than 1 % lost", (a_full[0.481], a_full[0.5]),
             {p: (ex[p][0.481], ex[p][0.5]) for p in PYRAMIDS_SHOWN},
             "what underestimating mu_s by 3.8 % costs"),
    ]
    return {"rows": rows, "assumptions": assumptions(), "hand_force_n": HAND_FORCE,
            "area_rel_tol": REL_TOL, "pyramids": list(PYRAMIDS_SHOWN)}

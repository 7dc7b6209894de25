"""Walking figure like those of the DCM walking papers: footsteps, VRP, DCM and CoM in the ground
plane, and their x and y over time, the references against the measured ones.

    plot_walk(steps, start_feet, WalkSeries(t, com, dcm, vrp, com_ref, dcm_ref, vrp_ref), "walk.png")
    plot_walk_plan(plan, dcm_reference, t, com, dcm, vrp, "walk.png")    # references from a plan

steps: the footsteps (world); start_feet: the soles before the walk; the series: times t (s) and
(n, 3) m, world: the measured CoM and DCM, the controller's commanded VRP and the references (the
controller's status gives them all over DDS; in the pure-Python loop they come from the DcmPlan).
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402


def _sole(ax, step, length: float, width: float, **kw) -> None:
    c, s = np.cos(step.yaw), np.sin(step.yaw)
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [length / 2, width / 2]
    ax.add_patch(Polygon(local @ np.array([[c, s], [-s, c]]) + [step.x, step.y], closed=True, **kw))


@dataclass(frozen=True)
class WalkSeries:
    """Time series of a walk: t (n,) s; com, dcm, vrp (commanded), com_ref, dcm_ref, vrp_ref (n, 3) m."""

    t: np.ndarray
    com: np.ndarray
    dcm: np.ndarray
    vrp: np.ndarray
    com_ref: np.ndarray
    dcm_ref: np.ndarray
    vrp_ref: np.ndarray


def plot_walk_plan(plan, dcm_reference, t, com, dcm, vrp, path: str | Path, title: str = "") -> Path:
    """plot_walk with the references sampled from `dcm_reference` (a DcmPlan in controller time)."""
    ref = [dcm_reference.sample(x) for x in t]
    measured = (np.asarray(a, dtype=float).reshape(-1, 3) for a in (com, dcm, vrp))
    series = WalkSeries(np.asarray(t, dtype=float), *measured, np.array([r.com for r in ref]),
                        np.array([r.xi for r in ref]), np.array([r.vrp for r in ref]))
    return plot_walk(plan.steps, list(plan.stance0.feet.values()), series, path, title)


def plot_walk(steps, start_feet, series: WalkSeries, path: str | Path, title: str = "",
              foot_size: tuple[float, float] = (0.22, 0.12)) -> Path:
    """Write the PNG; returns its path."""
    t = np.asarray(series.t, dtype=float)
    com, dcm, vrp, r_com, r_xi, r_vrp = (np.asarray(a, dtype=float).reshape(-1, 3) for a in (
        series.com, series.dcm, series.vrp, series.com_ref, series.dcm_ref, series.vrp_ref))
    fig = plt.figure(figsize=(11, 9))
    ax = fig.add_subplot(2, 1, 1)
    for f in start_feet:
        _sole(ax, f, *foot_size, fill=False, ec="grey", lw=1.0)
    for k, s in enumerate(steps):
        color = "tab:blue" if s.side == "left" else "tab:red"
        _sole(ax, s, *foot_size, fill=True, fc=color, alpha=0.15, ec=color, lw=1.0)
        ax.text(s.x, s.y, str(k + 1), ha="center", va="center", fontsize=7)
    ax.plot(r_vrp[:, 0], r_vrp[:, 1], "--", color="tab:green", lw=1.0, label="VRP reference")
    ax.plot(vrp[:, 0], vrp[:, 1], color="tab:green", lw=0.6, alpha=0.7, label="VRP commanded")
    ax.plot(r_xi[:, 0], r_xi[:, 1], "--", color="tab:purple", lw=1.2, label="DCM reference")
    ax.plot(dcm[:, 0], dcm[:, 1], color="tab:purple", lw=0.8, label="DCM measured")
    ax.plot(r_com[:, 0], r_com[:, 1], "--", color="k", lw=1.2, label="CoM reference")
    ax.plot(com[:, 0], com[:, 1], color="k", lw=0.8, label="CoM measured")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="best", fontsize=7, ncol=3)
    ax.set_title(title or f"walk: {len(steps)} footsteps (blue left, red right)")
    for i, name in enumerate("xy"):
        axt = fig.add_subplot(4, 1, 3 + i)
        axt.plot(t, r_vrp[:, i], "--", color="tab:green", lw=0.8, label="VRP ref")
        axt.plot(t, r_xi[:, i], "--", color="tab:purple", lw=1.0, label="DCM ref")
        axt.plot(t, dcm[:, i], color="tab:purple", lw=0.7, label="DCM")
        axt.plot(t, r_com[:, i], "--", color="k", lw=1.0, label="CoM ref")
        axt.plot(t, com[:, i], color="k", lw=0.7, label="CoM")
        axt.set_ylabel(f"{name} (m)")
        if i == 0:
            axt.legend(loc="upper left", fontsize=7, ncol=5)
    axt.set_xlabel("time (s)")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path

"""Figures like thesis Fig. 5.1 and 5.14: the contacts' ground projections, the feet-only polygon,
the normal-only region (hands frictionless) and the full region, m, world x-y (PNG, matplotlib)."""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from escher_core.model.names import FEET
from escher_core.support.contacts import SupportContact, feet, normal_only, supports
from escher_core.support.projection import support_region
from escher_core.support.thesis import ThesisRegion


def _closed(v: np.ndarray) -> np.ndarray:
    return np.vstack([v, v[:1]]) if len(v) else v


def draw_regions(ax, contacts: Sequence[SupportContact], mass: float, pyramid: str = "inner",
                 title: str = "", thesis: ThesisRegion | None = None) -> dict:
    """Draw one panel on a matplotlib axis; returns the regions' areas (m^2) by layer."""
    layers = [("full region", contacts, "#d62728", 0.35)]
    if supports(contacts):
        layers.append(("normal-only (hands mu = 0)", normal_only(contacts), "#1f77b4", 0.45))
    if feet(contacts) and supports(contacts):
        layers.append(("feet only", feet(contacts), "#7f7f7f", 0.5))
    areas = {}
    for label, cs, color, alpha in layers:
        r = support_region(cs, mass, pyramid)
        areas[label] = r.area_m2 if r.status == "ok" else None
        if r.status == "ok" and len(r.vertices) >= 3:
            v = r.vertices
            ax.fill(v[:, 0], v[:, 1], color=color, alpha=alpha,
                    label=f"{label}: {r.area_m2:.4f} m$^2$")
        else:
            ax.plot([], [], color=color, label=f"{label}: {r.status}")
    if thesis is not None:
        v = _closed(thesis.full)
        ax.plot(v[:, 0], v[:, 1], "k--", lw=1.0, label="thesis method (eq. 5.8, 5.9)")
    for c in contacts:
        p = _closed(c.points()[:, :2])
        style = dict(color="k", lw=1.5) if c.name in FEET else dict(color="#2ca02c", lw=2.5)
        if len(p) > 1:
            ax.plot(p[:, 0], p[:, 1], **style)
        ax.plot(*c.position[:2], "o", color=style["color"], ms=4)
        ax.annotate(f"{c.name}\nz {c.position[2]:.2f} m, mu {c.mu:g}", c.position[:2],
                    fontsize=7, xytext=(4, 4), textcoords="offset points")
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    return areas


def plot_contacts(contacts, mass: float, path: str, pyramid: str = "inner", title: str = "") -> dict:
    """One panel for a contact set, written to `path` (PNG)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 7))
    areas = draw_regions(ax, contacts, mass, pyramid, title or f"static CoM region ({pyramid} pyramid)")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return areas


def plot_panels(panels: Sequence[dict], mass: float, path: str, pyramid: str = "inner") -> None:
    """Several panels side by side; each dict has contacts, title and optionally thesis."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 6.5), squeeze=False)
    for ax, p in zip(axes[0], panels):
        draw_regions(ax, p["contacts"], mass, pyramid, p["title"], p.get("thesis"))
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)

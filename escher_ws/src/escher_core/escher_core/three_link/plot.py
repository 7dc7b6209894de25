"""Figures like thesis Figures 5.4-5.6: desired and measured F_T over time, with the mu_s F_N line."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from escher_core.three_link.scenario import PRELOAD, ThreeLinkRun  # noqa: E402


def _draw(ax, run: ThreeLinkRun, colour: str, label_k: bool, first: bool = True) -> None:
    tr, r = run.trace, run.result
    t = tr["t"] - PRELOAD       # the preload (normal force ramped in, F_T,d = 0) is at t < 0
    suffix = f" (k = {run.step:g} N)" if label_k else ""
    ax.plot(t, tr["f_t_desired"], color="tab:blue", lw=1.0,
            label="desired $F_T$" if first else None)
    ax.plot(t, tr["f_t"], color=colour, lw=1.2, label=f"measured $F_T$ (base sensor){suffix}")
    mt = [m.t - PRELOAD for m in r.measurements]
    ax.plot(mt, [m.f_t for m in r.measurements], "o", ms=3, color=colour)
    if r.t_max == r.t_max:   # not NaN
        ax.plot([r.t_max - PRELOAD], [r.f_t_max], "*", ms=12, color="black")


def plot_run(run: ThreeLinkRun, path: str) -> None:
    """One run: F_T,d, measured F_T, the end-of-period measurements, the maximum, mu_s F_N."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    _draw(ax, run, "tab:red", False)
    ax.axhline(run.mu_s * run.normal_force, ls="--", color="gray",
               label=rf"$\mu_s F_N$ = {run.mu_s * run.normal_force:.4g} N")
    ax.axhline(run.mu_k * run.normal_force, ls=":", color="gray",
               label=rf"$\mu_k F_N$ = {run.mu_k * run.normal_force:.4g} N")
    r = run.result
    setting = f"ramp {run.rate:g} N/s" if run.method == "fast" else f"k = {run.step:g} N"
    ax.set_title(rf"Three-link: $F_N$ = {run.normal_force:g} N, {setting}, "
                 rf"$\mu_s$ = {run.mu_s:g}, estimate {r.mu_s:.4f} ({run.error_percent:+.2f}%)")
    ax.set_xlabel("time since Algorithm 1 start (s)")
    ax.set_ylabel("tangential force $F_T$ (N)")
    ax.set_ylim(bottom=min(0.0, float(run.trace["f_t"].min())))
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_table(rows, path: str) -> None:
    """Table 5.1: one panel per simulation (I, II, III), the three step sizes in each."""
    sims = sorted({row["simulation"] for row, _ in rows}, key=["I", "II", "III"].index)
    fig, axes = plt.subplots(len(sims), 1, figsize=(9, 3.6 * len(sims)), squeeze=False)
    colours = ["tab:red", "tab:green", "tab:purple"]
    for ax, sim in zip(axes[:, 0], sims):
        runs = [run for row, run in rows if row["simulation"] == sim]
        for i, (run, colour) in enumerate(zip(runs, colours)):
            _draw(ax, run, colour, True, first=i == 0)
        run = runs[0]
        ax.axhline(run.mu_s * run.normal_force, ls="--", color="gray",
                   label=rf"$\mu_s F_N$ = {run.mu_s * run.normal_force:.4g} N")
        ax.set_title(rf"Simulation {sim}: $F_N$ = {run.normal_force:g} N, $\mu_s$ = {run.mu_s:g}, "
                     rf"$\mu_k$ = {run.mu_k:g}")
        ax.set_xlabel("time since Algorithm 1 start (s)")
        ax.set_ylabel("$F_T$ (N)")
        ax.grid(alpha=0.3)
        handles, labels = ax.get_legend_handles_labels()
        ax.legend(handles, labels, loc="lower right", fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)

"""Plots of an estimation run like thesis Figures 5.8-5.9: F_T and F_N over time, and mu."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot_run(records: list[dict], path: str | Path, mu_s_true: float | None = None, title: str = "",
             truth: list[tuple[float, float, float]] | None = None) -> Path:
    """records: dicts with elapsed (s), f_t, f_n, f_t_desired, f_n_desired (N), mu, mu_s. Writes a PNG.

    truth: optional (elapsed s, true F_T N, true F_N N) from the simulator, drawn thin for comparison.
    """
    t = [r["elapsed"] for r in records]
    fig, (ax_f, ax_mu) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    ax_f.plot(t, [r["f_t"] for r in records], label="F_T measured (eq. 5.3)", color="tab:blue")
    ax_f.plot(t, [r["f_t_desired"] for r in records], "--", label="F_T,d", color="tab:blue", alpha=0.6)
    ax_f.plot(t, [r["f_n"] for r in records], label="F_N measured (eq. 5.3)", color="tab:orange")
    ax_f.plot(t, [r["f_n_desired"] for r in records], "--", label="F_N,d", color="tab:orange", alpha=0.6)
    if truth:
        ax_f.plot([x[0] for x in truth], [x[1] for x in truth], color="navy", lw=0.8, label="F_T true (sim)")
        ax_f.plot([x[0] for x in truth], [x[2] for x in truth], color="saddlebrown", lw=0.8, label="F_N true (sim)")
    if mu_s_true is not None:
        ax_f.plot(t, [mu_s_true * r["f_n"] for r in records], ":", color="k", label="mu_s,true * F_N")
    ax_f.set_ylabel("hand force (N)")
    ax_f.legend(loc="upper left", fontsize=8)
    ax_f.grid(alpha=0.3)
    ax_mu.plot(t, [r["mu"] for r in records], label="F_T / F_N", color="tab:green", alpha=0.7)
    ax_mu.plot(t, [r["mu_s"] for r in records], label="mu_s estimate (eq. 5.4)", color="tab:red")
    if mu_s_true is not None:
        ax_mu.axhline(mu_s_true, color="k", ls=":", label="mu_s true")
    ax_mu.set_ylim(bottom=min(0.0, ax_mu.get_ylim()[0]), top=max(1.0, (mu_s_true or 0) * 1.5))
    ax_mu.set_xlabel("time since the start of the estimation (s)")
    ax_mu.set_ylabel("friction coefficient")
    ax_mu.legend(loc="upper left", fontsize=8)
    ax_mu.grid(alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def record_of(msg) -> dict:
    """A FrictionEstimate message (live or from a bag) as a plot record."""
    return {k: float(getattr(msg, k)) for k in
            ("elapsed", "f_t", "f_n", "f_t_desired", "f_n_desired", "mu", "mu_s")}

"""Benchmark: one static-equilibrium CoM region for two feet and one hand (issue 14: <= 5 ms).

    .venv/bin/python tools/bench_support_region.py [--runs 500] [--friction inner|outer]

Then the motion manager's part: a region check that recomputes, one that finds nothing changed,
and one signed distance (what each tick pays).

Builds ESCHER's Fig. 5.14 stance (escher_core.support.cases: both soles from the URDF, the left
palm pad on a wall at (0.4, 0.4, 1.2) m, mu 0.5, 150 N) and times support_region() end to end
(LP build + iterative projection) over many runs, with the hand's mu varied a little each run so
that no run repeats the previous one; prints the median and p90 (ms), the LP count, and the
time of one warm LP. The machine is shared: the wall-clock times include waiting for a core,
the thread's CPU time does not.
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from escher_core.support import support_region
from escher_core.support.cases import escher_mass, fig_5_14_contacts
from escher_core.support.equilibrium import EquilibriumLP


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--runs", type=int, default=500)
    p.add_argument("--friction", choices=("inner", "outer"), default="inner")
    args = p.parse_args()
    rng = np.random.default_rng(0)
    mass = escher_mass()
    times, cpu, lps = [], [], []
    for k in range(args.runs + 20):
        contacts = fig_5_14_contacts(hand_mu=float(rng.uniform(0.2, 0.8)))
        t0, c0 = time.perf_counter(), time.thread_time()
        region = support_region(contacts, mass, args.friction)
        dt, dc = time.perf_counter() - t0, time.thread_time() - c0
        if k >= 20:                     # the first runs warm up imports and caches
            times.append(dt * 1e3)
            cpu.append(dc * 1e3)
            lps.append(region.n_lp)
    lp = EquilibriumLP(fig_5_14_contacts(hand_mu=0.5), escher_mass(), args.friction)
    build = []
    for _ in range(200):
        t0 = time.perf_counter()
        EquilibriumLP(fig_5_14_contacts(hand_mu=0.5), escher_mass(), args.friction)
        build.append((time.perf_counter() - t0) * 1e3)
    warm = []
    for a in np.linspace(0.0, 2.0 * np.pi, 400, endpoint=False):
        t0 = time.perf_counter()
        lp.support([np.cos(a), np.sin(a)])
        warm.append((time.perf_counter() - t0) * 1e3)
    t, c = np.array(times), np.array(cpu)
    print(f"support region, two feet + one hand ({args.friction} pyramid), {args.runs} runs:")
    print(f"  wall: median {np.median(t):.3f} ms   p90 {np.percentile(t, 90):.3f} ms   "
          f"max {t.max():.3f} ms   (target <= 5 ms)")
    print(f"  CPU of this thread (what other processes' load does not inflate): median "
          f"{np.median(c):.3f} ms   p90 {np.percentile(c, 90):.3f} ms")
    print(f"  LPs per region: median {int(np.median(lps))}, max {max(lps)}")
    print(f"  LP build median {np.median(build):.3f} ms; one warm LP (next direction) median "
          f"{np.median(warm[1:]):.4f} ms")
    live(args.runs)
    return 0


def live(runs: int) -> None:
    """The motion manager's share (escher_core.motion.region): a check that recomputes (the hand's
    mu changed), a check that finds nothing changed, one signed distance (twice per tick)."""
    from escher_core.motion.region import SupportTracker, controller_defaults
    contacts = fig_5_14_contacts(hand_mu=0.5)
    frames = {c.name: (c.position, c.rotation) for c in contacts}
    support = {c.name: (c.max_normal_force, None) for c in contacts}   # (own normal-force limit N, own mu)
    tracker = SupportTracker(controller=controller_defaults())
    rng = np.random.default_rng(1)
    changed, same, dist, t = [], [], [], 0.0
    for k in range(runs + 20):
        tracker.set_controller_parameter("friction." + contacts[-1].name, float(rng.uniform(0.2, 0.8)))
        for samples in (changed, same):
            t += tracker.period
            c0 = time.thread_time()
            tracker.update(t, support, frames)
            if k >= 20:
                samples.append((time.thread_time() - c0) * 1e3)
        p = rng.uniform(-0.2, 0.3, 2)
        c0 = time.perf_counter()
        tracker.distance(p)
        dist.append((time.perf_counter() - c0) * 1e6)
    print(f"motion manager (escher_core.motion.region), CPU medians: a check that recomputes "
          f"{np.median(changed):.3f} ms, one that finds no change {1e3 * np.median(same):.1f} us; "
          f"signed distance of a point {np.median(dist[20:]):.1f} us (wall), {len(tracker.polygon.vertices)} vertices")


if __name__ == "__main__":
    raise SystemExit(main())

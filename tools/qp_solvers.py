#!/usr/bin/env python3
"""Compare QP solvers and formulations on the controller's own QPs (dump of tools/qp_dump.py).

    .venv/bin/python tools/qp_solvers.py [build/qp_dump.npz] [--rounds 3] [--ticks N] [--json]
        [--forms full,bounds,...] [--solvers osqp,daqp,...]

Every (formulation, solver) pair solves the dumped ticks in order, warm-started from the
previous tick where the solver can (as in the controller), in `--rounds` rounds with the pairs
interleaved, so that machine load hits all alike. Timed: the solver's update + solve calls only
(median and p90 over all ticks and rounds; the formulation's build time is printed apart).
Accuracy against the exact solution (quadprog's active set, qp_backends.reference_solve) of the
same formulation: the largest constraint violation (N, N m; rad/s^2 for the joint rows), the
objective gap (f - f*) / max(1, |f*|), and the largest joint-torque difference (N m) to the
reference solution of the controller's own formulation (`full`; "ref err" is that difference for
the formulation's own reference: what the formulation itself changes). The pseudo-solver
`controller` is the controller's own OSQP solution and solve time from the dump. Formulations: tools/qp_forms.py.
HPIPM has no wheel on PyPI (and needs BLASFEO built from source): not measured.
"""
from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from qp_forms import Qp, make_forms  # noqa: E402
from qp_backends import BACKENDS, reference_solve  # noqa: E402


def measure(forms: dict, backends: list[str], ticks: int, rounds: int, warmup: int) -> dict:
    qps = {name: [fn(k) for k in range(ticks)] for name, fn in forms.items()}
    ref = {name: [reference_solve(qp) for qp in qps[name]] for name in qps}
    tau_ref = [qps["full"][k].tau(ref["full"][k]) for k in range(ticks)] if "full" in qps else None
    pairs = [(f, s) for f in qps for s in backends if s != "controller" or f == "full"]
    out = {p: {"times": [], "iters": [], "fail": 0, "viol": [], "gap": [], "tau_err": []} for p in pairs}
    for r in range(rounds):
        order = pairs if r % 2 == 0 else pairs[::-1]
        for f, s in order:
            solver = BACKENDS[s]()
            rec = out[(f, s)]
            for k, qp in enumerate(qps[f]):
                y, it, ok, dt = solver.step(qp, first=(k == 0))
                if k < warmup:
                    continue                      # warm start and OSQP's adaptive rho settle
                rec["times"].append(dt)
                rec["iters"].append(it)
                if r > 0:
                    continue                      # accuracy once (deterministic solvers)
                if not ok or y is None or not np.all(np.isfinite(y)):
                    rec["fail"] += 1
                    continue
                fr = qp.objective(ref[f][k])
                rec["viol"].append(qp.violation(y))
                rec["gap"].append((qp.objective(y) - fr) / max(1.0, abs(fr)))
                if tau_ref is not None:
                    rec["tau_err"].append(float(np.max(np.abs(qp.tau(y) - tau_ref[k]))))
    summary = {}
    for (f, s), rec in out.items():
        t = np.array(rec["times"]) * 1e3
        summary[f"{f}/{s}"] = {
            "form": f, "solver": s, "size": qps[f][0].sizes(),
            "build_ms": float(np.median([qp.build_s for qp in qps[f]]) * 1e3),
            "median_ms": float(np.median(t)), "p90_ms": float(np.percentile(t, 90)),
            "iters": float(np.median(rec["iters"])), "failed": rec["fail"],
            "viol_max": float(np.max(rec["viol"], initial=0.0)),
            "gap_median": float(np.median(rec["gap"])) if rec["gap"] else float("nan"),
            "gap_max": float(np.max(rec["gap"])) if rec["gap"] else float("nan"),
            "tau_err_max": float(np.max(rec["tau_err"])) if rec["tau_err"] else float("nan"),
            "ref_tau_err_max": float(max(np.max(np.abs(qps[f][k].tau(ref[f][k]) - tau_ref[k]))
                                         for k in range(ticks))) if tau_ref is not None else float("nan"),
        }
    return summary


@contextlib.contextmanager
def quiet_stdout():
    """Silence the C solvers' own stdout prints (OSQP polishing) while measuring."""
    sys.stdout.flush()
    saved = os.dup(1)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
    try:
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dump", nargs="?", default="build/qp_dump.npz")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--ticks", type=int, default=0, help="first N ticks of the dump (0 = all)")
    ap.add_argument("--warmup", type=int, default=50,
                    help="first ticks solved but not counted (warm start settles; default 50)")
    ap.add_argument("--forms", default="full,bounds,elim,wrench,wrench_elim")
    ap.add_argument("--solvers", default=",".join(BACKENDS))
    ap.add_argument("--json", action="store_true", help="one JSON object instead of the table")
    args = ap.parse_args()
    d = dict(np.load(args.dump))
    forms_all = make_forms(d)
    forms = {f: forms_all[f] for f in args.forms.split(",")}
    bad = [s for s in args.solvers.split(",") if s not in BACKENDS] + [f for f in forms if f not in forms_all]
    if bad:
        print(f"unknown solver/form {bad}; solvers: {', '.join(BACKENDS)}; forms: {', '.join(forms_all)}",
              file=sys.stderr)
        return 2
    ticks = len(d["q"]) if args.ticks <= 0 else min(args.ticks, len(d["q"]))
    with quiet_stdout():
        summary = measure(forms, args.solvers.split(","), ticks, args.rounds, args.warmup)
    if args.json:
        print(json.dumps({"ticks": ticks, "rounds": args.rounds, "results": summary}, indent=1))
        return 0
    print(f"{ticks} ticks x {args.rounds} rounds from {args.dump}; times: solver update + solve")
    print(f"{'form/solver':28s} {'median ms':>9s} {'p90 ms':>8s} {'iter':>5s} {'fail':>4s} {'viol max':>9s} "
          f"{'gap med':>9s} {'gap max':>9s} {'tau err':>8s} {'ref err':>8s}  size (build ms)")
    for key, r in summary.items():
        print(f"{key:28s} {r['median_ms']:9.3f} {r['p90_ms']:8.3f} {r['iters']:5.0f} {r['failed']:4d} "
              f"{r['viol_max']:9.2e} {r['gap_median']:9.1e} {r['gap_max']:9.1e} {r['tau_err_max']:8.3f} {r['ref_tau_err_max']:8.3f}  "
              f"{r['size']} ({r['build_ms']:.3f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Dump the momentum controller's QP (P, q, A, l, u) for consecutive closed-loop ticks.

    .venv/bin/python tools/qp_dump.py [--ticks 400] [-o build/qp_dump.npz]

The standing + hand-on-box case of tools/bench_scene.py (two feet and the right hand in contact,
15 N on the palm, 1 kHz PyBullet): after it settled, every tick's QP exactly as the controller
handed it to OSQP, with OSQP's solution, its iteration count and solve time, and what the
smaller formulations of tools/qp_solvers.py need (the per-contact world wrench maps G, the
contact Jacobians and rotations, h and the row blocks of A). P is the full symmetric matrix.

It records the phase 1 formulation (92 variables, OSQP): run it on commit 0cfb1f6, the last
before the controller's QP became the DAQP wrench form (docs/performance.md, section 7); on a later
commit it exits 2 saying so. tools/qp_solvers.py reads its dump at any commit.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_scene import hand_on_box_loop  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=400, help="consecutive ticks to dump (default 400)")
    ap.add_argument("-o", "--output", default="build/qp_dump.npz", help="npz file (default build/qp_dump.npz)")
    args = ap.parse_args()
    if args.ticks < 1:
        print(f"--ticks must be >= 1, got {args.ticks}", file=sys.stderr)
        return 2
    loop = hand_on_box_loop()
    ctrl = loop.ctrl
    rec: dict[str, list] = {k: [] for k in ("P", "q", "A", "l", "u", "x", "iter", "solve_s", "tick_s",
                                            "h", "G", "J", "R", "tau")}
    qp = None
    for _ in range(args.ticks):
        st = loop.world.state()
        t0 = time.perf_counter()
        res = ctrl.step(st.q, st.v, st.time)
        tick = time.perf_counter() - t0
        if res.fallback:
            print(f"tick fell back: {res.message}", file=sys.stderr)
            return 1
        qp = ctrl._last_qp
        if not hasattr(qp, "_P"):
            print("qp_dump records the phase 1 OSQP formulation; this controller builds the DAQP wrench "
                  "form: run it on commit 0cfb1f6 (git worktree add /tmp/phase1 0cfb1f6)", file=sys.stderr)
            return 2
        rec["P"].append(qp._P.copy())
        rec["q"].append(qp._q.copy())
        rec["A"].append(qp._A.copy())
        rec["l"].append(qp._l.copy())
        rec["u"].append(qp._u.copy())
        rec["x"].append(qp.last_x.copy())
        rec["iter"].append(res.iterations)
        rec["solve_s"].append(qp.last_solve_time)
        rec["tick_s"].append(tick)
        rec["h"].append(ctrl.model.h.copy())
        rec["G"].append(np.stack([qp.G[c].copy() for c in qp.contacts]))
        rec["J"].append(np.stack([ctrl.model.contact_J[c].copy() for c in qp.contacts]))
        rec["R"].append(np.stack([ctrl.model.contact_pose[c][1].copy() for c in qp.contacts]))
        rec["tau"].append(res.tau.copy())
        loop.world.step(res.tau)
    out = Path(args.output)
    out.parent.mkdir(parents=True, exist_ok=True)
    s = qp._settings
    np.savez_compressed(
        out, **{k: np.array(v) for k, v in rec.items()},
        contacts=np.array(qp.contacts), nv=qp.model.nv, nj=qp.model.nj,
        r_force=qp.r_force, r_rho=qp.r_rho, r_qdd=qp.r_qdd, n_rho_per_contact=qp.layout.n_rho_per_contact,
        P_rows=qp._pr, P_cols=qp._pc, A_rows=qp._ar, A_cols=qp._ac,
        effort_limits=qp.model.effort_limits, max_violation=qp.max_violation,
        osqp_settings=np.array(sorted(f"{k}={v}" for k, v in s.items())))
    print(f"{args.ticks} ticks of {qp.nx} variables x {qp.m} constraints ({', '.join(qp.contacts)}) -> {out} "
          f"({out.stat().st_size / 1e6:.1f} MB); OSQP iterations median {int(np.median(rec['iter']))}, "
          f"solve median {np.median(rec['solve_s']) * 1e3:.3f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""`escher three-link`: thesis Section 5.3, Algorithm 1 on the simulated three-link arm.

    escher three-link --mu-s 0.36125 --mu-k 0.19125 --normal-force 5 --step 0.1 [--period 1.0]
                      [--hold-time 0] [--json] [--plot out.png]
    escher three-link --table [--json] [--plot out.png]     # the nine cases of Table 5.1
    escher three-link --method fast (--table | --mu-s .. --mu-k .. --normal-force ..) [--rate N/s]
        # the fast method (a ramp and the break, escher_core.estimation.fast): Table 5.1's three
        # settings, each within FAST_AGREE of the truth
"""
from __future__ import annotations

import argparse
import sys
import time

from escher_bringup.commands import output
from escher_bringup.commands.validate import finite_nonnegative, finite_positive
from escher_core.estimation import METHODS

AGREE = 0.001   # Table 5.1 acceptance: |ours - thesis| <= 0.001
FAST_AGREE = 1.0   # %, the fast method's acceptance (issue 16): |estimate - truth| <= 1 % of the truth


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("three-link", help="reproduce the thesis's three-link friction estimation "
                                          "(Section 5.3, Table 5.1)",
                       description="Simulate the three-link arm pressing on a wall with stick-slip "
                                   "friction and estimate mu_s with Algorithm 1 from the base "
                                   "force-torque sensor.")
    p.add_argument("--table", action="store_true",
                   help="run the nine cases of Table 5.1 (--method fast: its three settings)")
    p.add_argument("--method", choices=METHODS, default="steps",
                   help="steps: thesis Algorithm 1 (default); fast: a ramp of F_T,d and the break")
    p.add_argument("--rate", type=finite_positive("--rate"), default=None,
                   help="N/s, the fast method's ramp (default 0.5/s x F_N,d)")
    p.add_argument("--mu-s", type=finite_positive("--mu-s"), help="true static coefficient (> 0)")
    p.add_argument("--mu-k", type=finite_nonnegative("--mu-k"),
                   help="true kinetic coefficient (0 <= mu_k <= mu_s)")
    p.add_argument("--normal-force", type=finite_positive("--normal-force"), help="F_N,d in N (> 0)")
    p.add_argument("--step", type=finite_positive("--step"), help="k in N (> 0)")
    p.add_argument("--period", type=finite_positive("--period"), default=1.0,
                   help="step period in s (default 1; measured at the end of each period)")
    p.add_argument("--hold-time", type=finite_nonnegative("--hold-time"), default=0.0,
                   help="s the maximum must stay highest (default 0: stop at the first drop)")
    p.add_argument("--timeout", type=finite_positive("--timeout"), default=None,
                   help="s of Algorithm 1 time before giving up (default 600)")
    p.add_argument("--fine-step", type=finite_positive("--fine-step"), default=None,
                   help="N: after the coarse maximum, F_T,d = 0 for a period and a second pass from "
                        "F_T,max in these steps (< --step; default: one pass, the thesis's)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--plot", metavar="PNG", help="write a figure like thesis Figures 5.4-5.6")
    p.set_defaults(func=run, _parser=p)


def _check(args: argparse.Namespace) -> None:
    p = args._parser
    if args.plot:
        import os
        folder = os.path.dirname(os.path.abspath(args.plot))
        if not os.path.isdir(folder):
            p.error(f"argument --plot: folder {folder} does not exist")
    fast = args.method == "fast"
    if fast and (args.step is not None or args.fine_step is not None):
        p.error("--method fast ramps F_T,d: it takes --rate, not --step or --fine-step")
    if not fast and args.rate is not None:
        p.error("--rate is the fast method's: add --method fast (steps takes --step)")
    if fast and args.table and args.plot:
        p.error("--plot draws Table 5.1's step runs; with --method fast it takes one run (no --table)")
    if args.table:
        given = [f"--{n.replace('_', '-')}" for n in ("mu_s", "mu_k", "normal_force", "step", "fine_step")
                 if getattr(args, n) is not None]
        if given:
            p.error(f"--table runs the thesis cases; do not combine it with {', '.join(given)}")
        return
    needed = ("mu_s", "mu_k", "normal_force") + (() if fast else ("step",))
    missing = [f"--{n.replace('_', '-')}" for n in needed if getattr(args, n) is None]
    if missing:
        p.error(f"the following arguments are required (or use --table): {', '.join(missing)}")
    if args.mu_k > args.mu_s:
        p.error(f"argument --mu-k: must not exceed --mu-s ({args.mu_k} > {args.mu_s})")


def _run_one(args) -> int:
    from escher_core.three_link import run_three_link
    run = run_three_link(args.mu_s, args.mu_k, args.normal_force, args.step, period=args.period,
                         hold_time=args.hold_time, timeout=args.timeout, fine_step=args.fine_step,
                         method=args.method, rate=args.rate)
    s = run.summary()
    if args.plot:
        from escher_core.three_link.plot import plot_run
        plot_run(run, args.plot)
        s["plot"] = args.plot
    if args.json:
        print(output.dumps(s))
    else:
        print(f"mu_s estimate {s['mu_s_estimate']:.5f} (true {s['mu_s_true']:g}, "
              f"error {s['error_percent']:+.3f}%)")
        if args.method == "fast":
            print(f"mu_s sigma {s['mu_s_sigma']:.5f}; mu_k estimate {s['mu_k_estimate']:.5f} "
                  f"(true {s['mu_k_true']:g}, sigma {s['mu_k_sigma']:.5f})")
        print(f"F_T,max {s['f_t_max']:.5f} N at F_N {s['f_n_at_max']:.5f} N, "
              f"t = {s['t_max_s']:.3f} s; duration {s['duration_s']:.3f} s; "
              f"slip detected: {s['slip_detected']} ({s['reason']})")
    return 0 if s["slip_detected"] else 1


def _run_table(args) -> int:
    from escher_core.three_link import run_table
    start = time.perf_counter()

    def progress(i, n, row, run):
        print(f"[{i}/{n}] {row['simulation']:>3s} F_N {row['normal_force']:g} N k {row['step']:g} N: "
              f"mu_s {run.result.mu_s:.4f} (thesis {row['thesis_mu_s']:.3f}) "
              f"in {run.wall_time:.1f} s", file=sys.stderr, flush=True)

    print("running the 9 cases of Table 5.1 ...", file=sys.stderr, flush=True)
    rows = run_table(progress=progress)
    out = []
    for row, run in rows:
        s = run.summary()
        out.append({
            "simulation": row["simulation"], "normal_force": row["normal_force"],
            "step": row["step"], "mu_s_true": row["mu_s"], "mu_k_true": row["mu_k"],
            "thesis_mu_s": row["thesis_mu_s"], "mu_s_estimate": s["mu_s_estimate"],
            "difference": s["mu_s_estimate"] - row["thesis_mu_s"],
            "agrees": abs(s["mu_s_estimate"] - row["thesis_mu_s"]) <= AGREE + 1e-12,
            "error_percent": s["error_percent"], "f_t_max": s["f_t_max"],
            "f_n_at_max": s["f_n_at_max"], "duration_s": s["duration_s"],
            "slip_detected": s["slip_detected"], "reason": s["reason"]})
    wall = time.perf_counter() - start
    if args.plot:
        from escher_core.three_link.plot import plot_table
        plot_table(rows, args.plot)
    ok = all(r["agrees"] for r in out)
    if args.json:
        print(output.dumps({"rows": out, "all_agree": ok, "wall_time_s": wall,
                          **({"plot": args.plot} if args.plot else {})}))
    else:
        print(f"{'sim':>4s} {'F_N,d':>6s} {'k':>5s} {'mu_s':>8s} {'mu_k':>8s} {'thesis':>7s} "
              f"{'ours':>8s} {'error%':>8s} {'dur s':>6s}  agrees")
        for r in out:
            print(f"{r['simulation']:>4s} {r['normal_force']:6g} {r['step']:5.2f} "
                  f"{r['mu_s_true']:8.5f} {r['mu_k_true']:8.5f} {r['thesis_mu_s']:7.3f} "
                  f"{r['mu_s_estimate']:8.5f} {r['error_percent']:+8.3f} {r['duration_s']:6.1f}  "
                  f"{'yes' if r['agrees'] else 'NO'}")
        print(f"all nine within {AGREE} of the thesis: {'yes' if ok else 'NO'} "
              f"({wall:.1f} s)")
    return 0 if ok else 1


def _run_fast_table(args) -> int:
    """Table 5.1's three settings with the fast method: each within FAST_AGREE % of the truth."""
    from escher_core.three_link import run_table
    start = time.perf_counter()
    rows = run_table(method="fast", rate=args.rate)
    out = []
    for row, run in rows:
        s = run.summary()
        out.append({
            "simulation": row["simulation"], "normal_force": row["normal_force"],
            "mu_s_true": row["mu_s"], "mu_k_true": row["mu_k"], "method": "fast",
            **{key: s[key] for key in ("mu_s_estimate", "error_percent", "mu_s_sigma", "mu_k_estimate",
                                       "mu_k_sigma", "mu_k_error_percent", "f_t_max", "f_n_at_max",
                                       "duration_s", "slip_detected", "reason", "rate")},
            "agrees": bool(s["slip_detected"] and abs(s["error_percent"]) <= FAST_AGREE)})
    wall = time.perf_counter() - start
    ok = all(r["agrees"] for r in out)
    if args.json:
        print(output.dumps({"rows": out, "all_agree": ok, "wall_time_s": wall}))
    else:
        print(f"{'sim':>4s} {'F_N,d':>6s} {'mu_s':>8s} {'ours':>8s} {'error%':>8s} {'sigma':>8s} "
              f"{'mu_k':>8s} {'ours':>8s} {'dur s':>6s}  agrees")
        for r in out:
            print(f"{r['simulation']:>4s} {r['normal_force']:6g} {r['mu_s_true']:8.5f} "
                  f"{r['mu_s_estimate']:8.5f} {r['error_percent']:+8.3f} {r['mu_s_sigma']:8.5f} "
                  f"{r['mu_k_true']:8.5f} {r['mu_k_estimate']:8.5f} {r['duration_s']:6.2f}  "
                  f"{'yes' if r['agrees'] else 'NO'}")
        print(f"all three within {FAST_AGREE}% of the truth: {'yes' if ok else 'NO'} ({wall:.1f} s)")
    return 0 if ok else 1


def run(args: argparse.Namespace) -> int:
    _check(args)
    try:
        if args.table:
            return _run_fast_table(args) if args.method == "fast" else _run_table(args)
        return _run_one(args)
    except ValueError as err:     # a value the simulator or Algorithm 1 refused
        args._parser.error(str(err))

"""`escher estimate`: call the friction estimation service on a running graph, with progress."""
from __future__ import annotations

import argparse
import math
import sys

from escher_bringup.commands import output
from escher_bringup.commands.launch import namespace_argument
from escher_bringup.commands.validate import finite_nonnegative, finite_positive
from escher_core.estimation import METHODS
from escher_core.model import names


def add_estimate_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--hand", choices=names.HANDS, default="right_hand", help="the hand contact (default right_hand)")
    p.add_argument("--normal-force", type=finite_positive("--normal-force"), default=15.0,
                   help="F_N,d in N (default 15)")
    p.add_argument("--step", type=finite_positive("--step"), default=0.5, help="k in N (default 0.5)")
    p.add_argument("--period", type=finite_positive("--period"), default=1.0, help="step period in s (default 1)")
    p.add_argument("--hold-time", type=finite_nonnegative("--hold-time"), default=3.5,
                   help="s the maximum must stay highest (default 3.5, thesis 5.4.3)")
    p.add_argument("--max-tangential-force", type=finite_positive("--max-tangential-force"), default=30.0,
                   help="N (default 30)")
    p.add_argument("--direction", choices=tuple(names.TANGENTIAL_AXES), default="y",
                   help="tangential axis of the palm frame (default y, thesis 5.4.1)")
    p.add_argument("--start-time", type=finite_nonnegative("--start-time"), default=0.0,
                   help="s of sim time to start at (default 0: the next sensor tick); on a replay, the "
                        "recorded run's start_time (escher bag estimate --json prints it)")
    p.add_argument("--fine-step", type=finite_nonnegative("--fine-step"), default=0.0,
                   help="N: 0 = one pass (thesis, default); else, after the coarse maximum, F_T,d = 0 for a "
                        "period and a second pass from F_T,max in these steps (must be < --step)")
    p.add_argument("--method", choices=METHODS, default="steps",
                   help="steps: thesis Algorithm 1 (default); fast: a ramp of F_T,d and the break")
    p.add_argument("--ramp-rate", type=finite_positive("--ramp-rate"), default=0.0,
                   help="N/s, the fast method's ramp (default: the estimator's default_ramp_rate)")
    p.add_argument("--conservative-sigmas", type=finite_nonnegative("--conservative-sigmas"), default=0.0,
                   help="the controller gets mu_s - N x mu_s_sigma (default 0: the point estimate)")
    p.add_argument("--surface-id", default="", help="the surface's name in the surface memory (default: none)")
    p.add_argument("--json", action="store_true", help="print one JSON object")


def estimate_request(args: argparse.Namespace):
    from escher_interfaces.srv import EstimateFriction
    return EstimateFriction.Request(hand=args.hand, normal_force=args.normal_force, step=args.step,
                                    step_period=args.period, hold_time=args.hold_time,
                                    max_tangential_force=args.max_tangential_force, direction=args.direction,
                                    start_time=args.start_time, fine_step=args.fine_step, method=args.method,
                                    ramp_rate=args.ramp_rate, conservative_sigmas=args.conservative_sigmas,
                                    surface_id=args.surface_id)


def method_fields(response) -> dict:
    """The method and its uncertainty in a response (JSON-able)."""
    return {"method": response.method, "mu_s_sigma": float(response.mu_s_sigma),
            "mu_k_estimate": float(response.mu_k_estimate), "mu_k_sigma": float(response.mu_k_sigma),
            "mu_s_applied": float(response.mu_s_applied)}


def print_progress(msg) -> None:
    mu_s = f"{msg.mu_s:.3f}" if math.isfinite(msg.mu_s) else "  -  "
    print(f"\r  t {msg.elapsed:6.2f} s  F_T,d {msg.f_t_desired:5.2f} N  F_T {msg.f_t:6.2f} N  "
          f"F_N {msg.f_n:6.2f} N  mu_s {mu_s}  {msg.phase:10s}", end="", file=sys.stderr, flush=True)


EXIT_CANCELLED = 130   # 128 + SIGINT: the shell's status of a command ended by Ctrl-C


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("estimate", help="estimate the hand's static friction on a running graph "
                                        "(Ctrl-C cancels it: F_T,d ramps back to 0)")
    add_estimate_arguments(p)
    p.add_argument("--namespace", default="", type=namespace_argument, help="the graph's namespace (escher launch --namespace)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from escher_bringup.client import GraphClient, GraphError
    from escher_interfaces.msg import FrictionEstimate
    with GraphClient("escher_estimate", namespace=args.namespace) as client:
        try:
            response = client.estimate(estimate_request(args), on_progress=print_progress)
        except GraphError as err:
            return output.error(args, "estimate", str(err))
        except KeyboardInterrupt:
            return output.error(args, "estimate", "interrupted again while cancelling: the estimator ends the run "
                                "by itself", EXIT_CANCELLED)
    print(file=sys.stderr)
    cancelled = response.code == FrictionEstimate.CANCELLED
    out = {"success": bool(response.success), "cancelled": cancelled, "code": int(response.code),
           "mu_s_estimate": float(response.mu_s), "f_t_max": float(response.f_t_max),
           "f_n_at_max": float(response.f_n_at_max), "duration_s": float(response.duration),
           **method_fields(response), "message": response.message}
    print(output.dumps(out) if args.json else "\n".join(f"{k:14s} {v}" for k, v in out.items()))
    return 0 if response.success else EXIT_CANCELLED if cancelled else 1

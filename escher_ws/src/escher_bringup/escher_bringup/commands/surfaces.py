"""`escher surfaces list|forget ID [--path DB]`: the friction estimator's surface memory (issue 16,
escher_core.friction.surfaces), no ROS process needed."""
from __future__ import annotations

import argparse
import sys

from escher_bringup.commands import output


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("surfaces", help="list or forget the surfaces the friction estimator remembers")
    p.add_argument("--path", default="", help="the SQLite file (default: the friction estimator's "
                                               "surface_memory parameter's default, the user's data directory)")
    p.add_argument("--json", action="store_true", help="print JSON")
    actions = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    actions.add_parser("list", help="every remembered surface: mu_s, sigma, mu_k, estimates, confirmations")
    forget = actions.add_parser("forget", help="forget one surface: its next estimate runs in full")
    forget.add_argument("surface_id")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from escher_core.friction.config import EstimatorConfig
    from escher_core.friction.surfaces import SurfaceMemory
    memory = SurfaceMemory(args.path or EstimatorConfig.load().surface_memory)
    try:
        if args.action == "forget":
            known = memory.forget(args.surface_id)
            if not known:
                return output.error(args, "surfaces", f"surface {args.surface_id!r} is not known ({memory.path})")
            print(output.dumps({"success": True, "forgotten": args.surface_id}) if args.json
                  else f"forgot {args.surface_id} ({memory.path})")
            return 0
        surfaces = [s.as_dict() for s in memory.surfaces()]
    except ValueError as err:
        return output.error(args, "surfaces", str(err), 2)
    if args.json:
        print(output.dumps({"path": str(memory.path), "surfaces": surfaces}))
    elif not surfaces:
        print(f"no surfaces remembered ({memory.path})", file=sys.stderr)
    else:
        print(f"{'surface':20s} {'mu_s':>7s} {'sigma':>7s} {'mu_k':>7s} {'sigma':>7s} {'est':>4s} {'conf':>5s}")
        for s in surfaces:
            print(f"{s['id']:20s} {s['mu_s']:7.4f} {s['mu_s_sigma']:7.4f} {s['mu_k']:7.4f} "
                  f"{s['mu_k_sigma']:7.4f} {s['estimates']:4d} {s['confirmations']:5d}")
    return 0

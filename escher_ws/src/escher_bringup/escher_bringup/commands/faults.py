"""`escher faults`: the fault matrix headless (issue 18, escher_bringup/fault_matrix.py).

Launches the box scene's graph like `escher demo`, leans the right palm on the box, runs every row
(or those named with --rows) and prints a table fault / expected / observed / pass, or with --json
one object {"success", "rows": [{fault, expected, observed, pass, figures...}]}. Exit 0 when every
row passed, 1 otherwise.
"""
from __future__ import annotations

import argparse
import sys
import time

from escher_bringup.commands import output
from escher_bringup.commands.launch import add_sensor_arguments, graph_nodes


def say(text: str) -> None:
    print(f"[faults] {text}", file=sys.stderr, flush=True)


def register(sub: argparse._SubParsersAction) -> None:
    from escher_bringup.fault_matrix import ROW_ORDER
    p = sub.add_parser("faults", help="headless: inject each fault of the matrix, judge on the ground truth")
    p.add_argument("--rows", nargs="+", choices=ROW_ORDER, default=list(ROW_ORDER), metavar="ROW",
                   help=f"rows to run, in the matrix's order (default all: {', '.join(ROW_ORDER)})")
    add_sensor_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from escher_bringup.client import GraphClient, GraphError
    from escher_bringup.fault_matrix import COMMAND_TIMEOUT, MU_S_TRUE, ROW_ORDER, FaultMatrix, MatrixError
    from escher_bringup.graph import Graph

    wall0 = time.monotonic()
    nodes = graph_nodes("box", mu_s=MU_S_TRUE, mu_k=0.4, sensors=args.sensors, seed=args.seed)
    nodes[0].params["command_timeout"] = COMMAND_TIMEOUT
    rows = [r for r in ROW_ORDER if r in args.rows]
    results = []
    with Graph(nodes) as graph, GraphClient("escher_faults") as client:
        matrix = FaultMatrix(client, say, graph=graph)
        try:
            say(f"starting {', '.join(spec.name for spec in nodes)}")
            matrix.prepare()
            for name in rows:
                if graph.dead():
                    raise GraphError(f"{graph.dead()} exited: see build/logs/")
                say(f"row {name}")
                results.append(matrix.run(name))
                say(f"  {'pass' if results[-1].passed else 'FAIL'}: {results[-1].observed}")
        except (GraphError, MatrixError) as err:
            return output.error(args, "faults", str(err))
    success = all(r.passed for r in results)
    if args.json:
        print(output.dumps({"success": success, "rows": [r.as_dict() for r in results],
                            "wall_time_s": time.monotonic() - wall0}))
    else:
        width = max(len(r.fault) for r in results)
        print(f"{'fault':{width}s}  pass  expected / observed")
        for r in results:
            print(f"{r.fault:{width}s}  {'yes ' if r.passed else 'NO  '}  {r.expected}\n{'':{width}s}        {r.observed}")
    return 0 if success else 1

"""`escher walk`: launch the graph on the standing scenario, walk to a goal of the stance frame over
DDS (Walk, or Walk Manipulate with the right arm under joint teleop), stand still, report.

    escher walk --x 2.0 [--y 0] [--yaw-deg 0] [--manipulate] [--push-newtons N] [--json] [--plot PNG]

The nodes walk on what they sense; this command reads the simulator's ground truth
(ground_truth/pelvis/odom with the joint states) for its own report and plot only: the pelvis is
meant to end where it started relative to the stance frame, carried to the goal.
"""
from __future__ import annotations

import argparse
import math
import sys
import time

from escher_bringup.commands import output
from escher_bringup.commands.validate import finite_nonnegative, finite_number
from escher_core import paths


def say(text: str) -> None:
    print(f"[walk] {text}", file=sys.stderr, flush=True)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("walk", help="headless: stand, walk to a goal over DDS, stand 2 s, report")
    number = lambda name: finite_number(name, -math.inf)  # noqa: E731
    p.add_argument("--x", type=number("--x"), default=0.0, help="m forward in the stance frame")
    p.add_argument("--y", type=number("--y"), default=0.0, help="m to the left")
    p.add_argument("--yaw-deg", type=number("--yaw-deg"), default=0.0, help="deg, counter-clockwise")
    p.add_argument("--step-length", type=finite_nonnegative("--step-length"), default=0.0,
                   help="m per step at most (default 0: the motion manager's max_step_length)")
    p.add_argument("--step-duration", type=finite_nonnegative("--step-duration"), default=0.0,
                   help="s of single support (default 0: the motion manager's single_support)")
    p.add_argument("--manipulate", action="store_true",
                   help="walk_manipulate: the right arm under joint teleop (moved up first), its error reported")
    p.add_argument("--push-newtons", type=finite_nonnegative("--push-newtons"), default=0.0,
                   help="N: push the pelvis sideways for 0.1 s in the single support of the third step")
    p.add_argument("--settle", type=finite_nonnegative("--settle"), default=2.0, help="s to stand after the walk")
    p.add_argument("--record", metavar="PATH", help="record the run to this MCAP bag")
    p.add_argument("--plot", metavar="PNG", default=str(paths.repo_root() / "build" / "walk" / "walk.png"),
                   help="footsteps, VRP, DCM and CoM against their references (default build/walk/walk.png)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from escher_bringup.client import GraphClient, GraphError
    from escher_bringup.commands.launch import graph_nodes
    from escher_bringup.graph import Graph
    from escher_bringup.walk_session import WalkSession

    wall0 = time.monotonic()
    goal = (args.x, args.y, math.radians(args.yaw_deg))
    with Graph(graph_nodes("standing", args.record)) as graph, GraphClient("escher_walk") as client:
        session = WalkSession(client, graph)
        try:
            session.stand(manipulate=args.manipulate)
            say(f"behavior -> {session.behavior}")
            result = session.walk_to(*goal, step_length=args.step_length, step_duration=args.step_duration,
                                     push_newtons=args.push_newtons, settle=args.settle, plot=args.plot, say=say)
        except GraphError as err:
            return output.error(args, "walk", str(err))
        finally:
            session.close()
    result["wall_time_s"] = time.monotonic() - wall0
    if args.json:
        print(output.dumps(result))
    else:
        for key, value in result.items():
            print(f"{key:28s} {value}")
    return 0 if result["success"] else 1


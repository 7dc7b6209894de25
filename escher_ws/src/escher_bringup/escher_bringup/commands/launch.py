"""`escher launch`: start the four nodes (and optionally the bag recorder) as separate processes."""
from __future__ import annotations

import argparse
import time

from escher_bringup.graph import Graph, NodeSpec
from escher_core import topics


def graph_nodes(scenario: str, record: str | None = None, mu_s: float | None = None,
                mu_k: float | None = None, lockstep: bool = True, robot_x_offset: float = 0.0) -> list[NodeSpec]:
    comms = {"scenario": scenario, "lockstep": lockstep}
    if robot_x_offset:
        comms["robot_x_offset"] = robot_x_offset
    if mu_s is not None:
        comms["box_mu_s"] = mu_s
    if mu_k is not None:
        comms["box_mu_k"] = mu_k
    nodes = [NodeSpec(topics.COMMS_MANAGER, comms), NodeSpec(topics.MOMENTUM_CONTROLLER),
             NodeSpec(topics.MOTION_MANAGER), NodeSpec(topics.FRICTION_ESTIMATOR)]
    if record:
        # log time = header stamp: deterministic in lockstep, so a replay reproduces the run
        nodes.insert(0, NodeSpec(topics.BAG_RECORDER, {"output": record, "use_sim_time": True, "log_time": "header"}))
    return nodes


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("launch", help="start the node graph (comms, controller, motion, estimator)")
    p.add_argument("--scenario", default="box", help="config/scenario_<NAME>.yaml (default: box)")
    p.add_argument("--record", metavar="PATH", help="record the run to this MCAP bag")
    p.add_argument("--real-time", action="store_true", help="free-running real time instead of lockstep")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    nodes = graph_nodes(args.scenario, args.record, lockstep=not args.real_time)
    with Graph(nodes, echo=True) as graph:
        try:
            while True:
                dead = graph.dead()
                if dead:
                    print(f"escher launch: {', '.join(dead)} exited; stopping the graph")
                    return 1
                time.sleep(0.5)
        except KeyboardInterrupt:
            return 0

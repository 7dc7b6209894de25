"""`escher launch`: start the graph (comms, controller, motion, estimator, robot_state_publisher;
optionally the bag recorder) as separate processes, in a namespace if asked."""
from __future__ import annotations

import argparse
import time
from pathlib import Path

from escher_bringup.commands.view import add_view_arguments
from escher_bringup.graph import Graph, NodeSpec
from escher_core import topics


def graph_nodes(scenario: str, record: str | None = None, mu_s: float | None = None,
                mu_k: float | None = None, lockstep: bool = True, view_port: int | None = None) -> list[NodeSpec]:
    """The graph's nodes; view_port: with the live view on that port."""
    comms = {"scenario": scenario, "lockstep": lockstep}
    if mu_s is not None:
        comms["box_mu_s"] = mu_s
    if mu_k is not None:
        comms["box_mu_k"] = mu_k
    nodes = [NodeSpec(topics.COMMS_MANAGER, comms), NodeSpec(topics.MOMENTUM_CONTROLLER),
             NodeSpec(topics.MOTION_MANAGER), NodeSpec(topics.FRICTION_ESTIMATOR),
             NodeSpec(topics.ROBOT_STATE_PUBLISHER)]
    if view_port is not None:
        nodes.append(NodeSpec(topics.LIVE_VIEW, {"port": view_port}))
    if record:
        # log time = header stamp: deterministic in lockstep, so a replay reproduces the run
        nodes.insert(0, NodeSpec(topics.BAG_RECORDER, {"output": record, "use_sim_time": True, "log_time": "header"}))
    return nodes


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("launch", help="start the node graph (comms, controller, motion, estimator, robot_state_publisher)")
    p.add_argument("--scenario", default="box", help="config/scenario_<NAME>.yaml (default: box)")
    p.add_argument("--record", metavar="PATH", help="record the run to this MCAP bag")
    p.add_argument("--real-time", action="store_true", help="free-running real time instead of lockstep")
    add_graph_arguments(p)
    add_view_arguments(p)
    p.set_defaults(func=run)


def add_graph_arguments(p: argparse.ArgumentParser) -> None:
    """--namespace and --params-file, shared by the commands that start a graph."""
    p.add_argument("--namespace", default="", type=namespace_argument,
                   help="run the whole graph under this namespace, e.g. r1 (its topics /r1/..., its clock /r1/clock)")
    p.add_argument("--params-file", metavar="FILE", type=params_file_argument,
                   help="a ROS 2 parameter file (NODE: ros__parameters: ...; under a namespace /NS/NODE or "
                        "/**/NODE) given to every node")


def namespace_argument(value: str) -> str:
    try:
        return topics.check_namespace(value)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None


def params_file_argument(value: str) -> str:
    if not Path(value).is_file():
        raise argparse.ArgumentTypeError(f"parameter file {value} does not exist")
    return str(Path(value).resolve())


def run(args: argparse.Namespace) -> int:
    nodes = graph_nodes(args.scenario, args.record, lockstep=not args.real_time,
                        view_port=args.view_port if args.view else None)
    with Graph(nodes, echo=True, namespace=args.namespace, params_file=args.params_file) as graph:
        try:
            while True:
                dead = graph.dead()
                if dead:
                    print(f"escher launch: {', '.join(dead)} exited; stopping the graph")
                    return 1
                time.sleep(0.5)
        except KeyboardInterrupt:
            return 0

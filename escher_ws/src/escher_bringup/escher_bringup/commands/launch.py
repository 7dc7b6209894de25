"""`escher launch`: start the graph's nodes (and optionally the bag recorder) as separate processes,
in a namespace if asked: the comms manager (the hardware stand-in), the state estimator, the
momentum controller, the motion manager, the friction estimator and robot_state_publisher."""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import yaml

from escher_bringup.commands.view import add_view_arguments
from escher_bringup.graph import Graph, NodeSpec
from escher_core import paths, topics


def start_pose(scenario: str, robot_x_offset: float = 0.0) -> dict:
    """The state estimator's start pose (initial_xy m, initial_yaw rad) where the scenario puts the
    robot (its `robot:` base_xy and base_yaw, moved by `robot_x_offset` m along x): what an operator
    tells a robot about where it stands.
    `scenario` is a name (config/scenario_<name>.yaml) or a .yaml path; the comms manager checks the file."""
    path = Path(scenario) if scenario.endswith((".yaml", ".yml")) else paths.config(f"scenario_{scenario}.yaml")
    try:
        robot = (yaml.safe_load(path.read_text()) or {}).get("robot") or {}
    except (OSError, yaml.YAMLError, AttributeError):
        return {}       # the comms manager refuses the scenario, saying why
    pose = {}
    if isinstance(robot.get("base_xy"), list):
        pose["initial_xy"] = [float(v) for v in robot["base_xy"]]
        pose["initial_xy"][0] += robot_x_offset
    elif robot_x_offset:
        pose["initial_xy"] = [robot_x_offset, 0.0]
    if isinstance(robot.get("base_yaw"), (int, float)):
        pose["initial_yaw"] = float(robot["base_yaw"])
    return pose


def graph_nodes(scenario: str, record: str | None = None, mu_s: float | None = None,
                mu_k: float | None = None, lockstep: bool = True, sensors: str | None = None,
                seed: int | None = None, robot_x_offset: float = 0.0,
                view_port: int | None = None) -> list[NodeSpec]:
    """The node specs of a run: `sensors` a profile name (None: the scenario's), `seed` the sensor
    noise and model error seed (None: the scenario's), `robot_x_offset` m the robot starts moved
    along x from the scenario's pose (the state estimator is told the same start), `view_port`:
    with the live view on that port."""
    comms = {"scenario": scenario, "lockstep": lockstep}
    if robot_x_offset:
        comms["robot_x_offset"] = robot_x_offset
    if mu_s is not None:
        comms["box_mu_s"] = mu_s
    if mu_k is not None:
        comms["box_mu_k"] = mu_k
    if sensors is not None:
        comms["sensors"] = sensors
    if seed is not None:
        comms["sensor_seed"] = seed
    nodes = [NodeSpec(topics.COMMS_MANAGER, comms), NodeSpec(topics.STATE_ESTIMATOR, start_pose(scenario, robot_x_offset)),
             NodeSpec(topics.MOMENTUM_CONTROLLER), NodeSpec(topics.MOTION_MANAGER), NodeSpec(topics.FRICTION_ESTIMATOR),
             NodeSpec(topics.ROBOT_STATE_PUBLISHER)]
    if view_port is not None:
        nodes.append(NodeSpec(topics.LIVE_VIEW, {"port": view_port}))
    if record:
        # log time = header stamp: deterministic in lockstep, so a replay reproduces the run
        nodes.insert(0, NodeSpec(topics.BAG_RECORDER, {"output": record, "use_sim_time": True, "log_time": "header"}))
    return nodes


def add_sensor_arguments(p: argparse.ArgumentParser) -> None:
    """--sensors and --seed (the comms manager's sensor profile and its seed)."""
    p.add_argument("--sensors", metavar="PROFILE", help="sensor profile, config/sensors_<PROFILE>.yaml: "
                   "realistic or ideal (default: the scenario's, realistic)")
    p.add_argument("--seed", type=int, help="seed of the sensor noise and the model error (default: the scenario's)")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("launch", help="start the node graph (comms, state estimator, controller, motion, "
                       "friction estimator, robot_state_publisher)")
    p.add_argument("--scenario", default="box", help="config/scenario_<NAME>.yaml (default: box)")
    add_sensor_arguments(p)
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
    nodes = graph_nodes(args.scenario, args.record, lockstep=not args.real_time, sensors=args.sensors, seed=args.seed,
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

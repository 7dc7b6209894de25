"""`escher launch`: start the graph's nodes (and optionally the bag recorder) as separate processes:
the comms manager (the hardware stand-in), the state estimator, the momentum controller, the
motion manager and the friction estimator."""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import yaml

from escher_bringup.graph import Graph, NodeSpec
from escher_core import paths, topics


def start_pose(scenario: str) -> dict:
    """The state estimator's start pose (initial_xy m, initial_yaw rad) where the scenario puts the
    robot (its `robot:` base_xy and base_yaw): what an operator tells a robot about where it stands.
    `scenario` is a name (config/scenario_<name>.yaml) or a .yaml path; the comms manager checks the file."""
    path = Path(scenario) if scenario.endswith((".yaml", ".yml")) else paths.config(f"scenario_{scenario}.yaml")
    try:
        robot = (yaml.safe_load(path.read_text()) or {}).get("robot") or {}
    except (OSError, yaml.YAMLError, AttributeError):
        return {}       # the comms manager refuses the scenario, saying why
    pose = {}
    if isinstance(robot.get("base_xy"), list):
        pose["initial_xy"] = [float(v) for v in robot["base_xy"]]
    if isinstance(robot.get("base_yaw"), (int, float)):
        pose["initial_yaw"] = float(robot["base_yaw"])
    return pose


def graph_nodes(scenario: str, record: str | None = None, mu_s: float | None = None,
                mu_k: float | None = None, lockstep: bool = True, sensors: str | None = None,
                seed: int | None = None) -> list[NodeSpec]:
    """The node specs of a run: `sensors` a profile name (None: the scenario's), `seed` the sensor
    noise and model error seed (None: the scenario's)."""
    comms = {"scenario": scenario, "lockstep": lockstep}
    if mu_s is not None:
        comms["box_mu_s"] = mu_s
    if mu_k is not None:
        comms["box_mu_k"] = mu_k
    if sensors is not None:
        comms["sensors"] = sensors
    if seed is not None:
        comms["sensor_seed"] = seed
    nodes = [NodeSpec(topics.COMMS_MANAGER, comms), NodeSpec(topics.STATE_ESTIMATOR, start_pose(scenario)),
             NodeSpec(topics.MOMENTUM_CONTROLLER), NodeSpec(topics.MOTION_MANAGER), NodeSpec(topics.FRICTION_ESTIMATOR)]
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
    p = sub.add_parser("launch", help="start the node graph (comms, state estimator, controller, motion, friction estimator)")
    p.add_argument("--scenario", default="box", help="config/scenario_<NAME>.yaml (default: box)")
    add_sensor_arguments(p)
    p.add_argument("--record", metavar="PATH", help="record the run to this MCAP bag")
    p.add_argument("--real-time", action="store_true", help="free-running real time instead of lockstep")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    nodes = graph_nodes(args.scenario, args.record, lockstep=not args.real_time, sensors=args.sensors, seed=args.seed)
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

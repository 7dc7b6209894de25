"""Start the escher node graph as separate processes (what a launch file does on a full ROS install).

There is no ros2 launch on PyPI; `Graph` starts each node executable as its own process with
`--ros-args` parameters, prefixes and collects their output, and stops them all on exit
(SIGINT first, as ros2 launch does, then SIGKILL). Each node takes its defaults from its own
definition file (config/<node>.yaml); a ROS 2 parameter file (`params_file`, given to every node as
`--params-file`) and then a NodeSpec's params override them.

A namespace puts the whole graph under it: every node gets `-r __ns:=/<ns>` (the names are
relative, escher_core.topics) and `-r /clock:=/<ns>/clock`, so that each graph in a DDS domain
keeps its own sim time (rclpy's time source subscribes to the absolute /clock).
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from escher_core import paths, topics

# node name -> python module with main()
NODES = {
    topics.COMMS_MANAGER: "escher_comms.comms_manager",
    topics.MOMENTUM_CONTROLLER: "escher_control.momentum_controller",
    topics.MOTION_MANAGER: "escher_motion.motion_manager",
    topics.FRICTION_ESTIMATOR: "escher_friction.friction_estimator",
    topics.STATE_ESTIMATOR: "escher_state.state_estimator",
    topics.BAG_RECORDER: "escher_bringup.bag_recorder",
    topics.ROBOT_STATE_PUBLISHER: "escher_description.robot_state_publisher",
    topics.BAG_PLAYER: "escher_bringup.bag_player",
    topics.LIVE_VIEW: "escher_bringup.live_view",
}


def namespace_args(namespace: str) -> list[str]:
    """The remappings that put a node under `namespace` ("" or "r1" or "/r1"), its clock with it."""
    ns = topics.check_namespace(namespace)
    if not ns:
        return []
    return ["-r", f"__ns:={ns}", "-r", f"{topics.CLOCK}:={topics.clock(ns)}"]


def ros_args(params: dict) -> list[str]:
    """`--ros-args -p key:=value ...` of a parameter dict (lists as YAML lists)."""
    args = ["--ros-args"]
    for key, value in params.items():
        if isinstance(value, bool):
            value = "true" if value else "false"
        elif isinstance(value, (list, tuple)):
            value = "[" + ",".join(f"'{v}'" if isinstance(v, str) else str(v) for v in value) + "]"
        args += ["-p", f"{key}:={value}"]
    return args


@dataclass
class NodeSpec:
    name: str
    params: dict = field(default_factory=dict)


class Graph:
    """The node processes of one run; a context manager."""

    def __init__(self, nodes: list[NodeSpec], log_dir: Path | None = None, echo: bool = False,
                 env: dict[str, str] | None = None, namespace: str = "", params_file: str | None = None):
        self.nodes = nodes
        self.namespace = topics.check_namespace(namespace)
        if params_file is not None and not Path(params_file).is_file():
            raise ValueError(f"parameter file {params_file} does not exist")
        self.params_file = params_file
        self.log_dir = log_dir or paths.work_dir("logs")
        self.echo = echo
        self.env = dict(env or os.environ)
        self.env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        self.env["PYTHONUNBUFFERED"] = "1"
        self.procs: dict[str, subprocess.Popen] = {}
        self.threads: list[threading.Thread] = []

    def command(self, spec: NodeSpec) -> list[str]:
        if spec.name not in NODES:
            raise ValueError(f"unknown node '{spec.name}' (known: {', '.join(NODES)})")
        args = ros_args(spec.params) + namespace_args(self.namespace)
        if self.params_file:
            args += ["--params-file", str(self.params_file)]
        return [sys.executable, "-m", NODES[spec.name]] + args

    def start(self) -> "Graph":
        self.log_dir.mkdir(parents=True, exist_ok=True)
        for spec in self.nodes:
            self._spawn(spec, "w")
        return self

    def _spawn(self, spec: NodeSpec, mode: str) -> None:
        log = open(self.log_path(spec.name), mode)
        proc = subprocess.Popen(self.command(spec), env=self.env, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True, bufsize=1)
        self.procs[spec.name] = proc
        thread = threading.Thread(target=self._pump, args=(spec.name, proc, log), daemon=True)
        thread.start()
        self.threads.append(thread)

    def kill(self, name: str) -> None:
        """SIGKILL node `name` (a process fault, issue 18: no shutdown, no goodbye on DDS)."""
        proc = self._proc(name)
        proc.kill()
        proc.wait(10)

    def restart(self, name: str) -> None:
        """Start node `name` again, as it was launched (its log goes on in the same file)."""
        if self._proc(name).poll() is None:
            raise ValueError(f"node '{name}' is still running: kill it first")
        self._spawn(next(spec for spec in self.nodes if spec.name == name), "a")

    def _proc(self, name: str) -> subprocess.Popen:
        if name not in self.procs:
            raise ValueError(f"node '{name}' is not in this graph (its nodes: {', '.join(self.procs)})")
        return self.procs[name]

    def _pump(self, name: str, proc: subprocess.Popen, log) -> None:
        for line in proc.stdout:
            log.write(line)
            log.flush()
            if self.echo:
                sys.stderr.write(f"[{name}] {line}")
        log.close()

    def dead(self) -> list[str]:
        """Names of the nodes whose process has exited."""
        return [name for name, proc in self.procs.items() if proc.poll() is not None]

    def log_path(self, name: str) -> Path:
        """<log_dir>/<node>.log, <log_dir>/<ns>_<node>.log under a namespace."""
        prefix = self.namespace.strip("/").replace("/", "_") + "_" if self.namespace else ""
        return self.log_dir / f"{prefix}{name}.log"

    def log(self, name: str) -> str:
        path = self.log_path(name)
        return path.read_text() if path.exists() else ""

    def stop(self, timeout: float = 15.0) -> None:
        """SIGINT to every node at once, SIGKILL to those still running after `timeout` s (wall);
        the recorder last, so that it records the others' final messages."""
        nodes = [n for n in self.procs if n != topics.BAG_RECORDER]
        for group in (nodes, [n for n in self.procs if n == topics.BAG_RECORDER]):
            procs = [self.procs[n] for n in group]
            for proc in procs:
                if proc.poll() is None:
                    proc.send_signal(signal.SIGINT)
            deadline = time.monotonic() + timeout
            for proc in procs:
                try:
                    proc.wait(max(0.0, deadline - time.monotonic()))
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait(5)
        for thread in self.threads:
            thread.join(2)

    def __enter__(self) -> "Graph":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

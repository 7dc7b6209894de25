"""Helpers of the DDS tests: node processes on an isolated DDS domain, and a probe node in the
test process (no tests here).

Every test that talks DDS starts the real node executables as separate processes, with its own
ROS_DOMAIN_ID (DOMAINS: one id per test subject, written once, so that two tests of one run never
share a domain) and localhost-only discovery, and talks to them from a probe node in its own rclpy
context on the same domain.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

from escher_ros.session import Session

ROOT = Path(__file__).resolve().parents[2]
LOGS = ROOT / "build" / "test-logs"

# the DDS domain of each test subject (ROS_DOMAIN_ID 0-101 on Linux)
DOMAINS: dict[str, int] = {
    "motion_manager": 31,
    "control_node": 41, "control_node_no_motion_manager": 42,
    "bag_recorder_sigint": 50, "bag_recorder_sigterm": 51, "bag_recorder_errors": 52,
    "bag_player": 53, "bag_player_window": 54, "bag_player_errors": 55,
    "bag_recorder_stall_shallow": 56, "bag_recorder_stall_deep": 57, "bag_recorder_sim_time": 58,
    "node_parameters": 59,
    "comms_manager": 61, "comms_manager_errors": 60,
    "lockstep_pipeline": 64,
    "friction_estimator": 62,
    "control_node_table": 63,
    "multicontact": 65,
    "end_to_end": 66, "end_to_end_offline": 67, "end_to_end_large_step": 68,
    "bag_replay": 69,
    "namespaces": 80, "robot_state_publisher": 81, "estimate_cancel": 82, "live_page": 83, "colcon_install": 84,
    "bag_cli": 85,
    "bag_durability": 70, "bag_durability_kill": 71,   # tools/bag_durability.py --domain 70
    "state_estimation": 72,
    "support_region": 73,
    "walking": 74, "teleop": 75, "walk_in_demo": 76,
    "fast_estimation": 86, "fast_estimation_offline": 87, "surface_memory": 89,
    "faults": 88,
}
assert len(set(DOMAINS.values())) == len(DOMAINS), "two test subjects share a DDS domain"


def domain(subject: str) -> int:
    """The DDS domain of a test subject; KeyError listing the known subjects."""
    if subject not in DOMAINS:
        raise KeyError(f"no DDS domain for {subject!r}; known: {', '.join(DOMAINS)}")
    return DOMAINS[subject]


def ros_env(domain_id: int) -> dict[str, str]:
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(domain_id)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env["PYTHONUNBUFFERED"] = "1"
    return env


class NodeProcess:
    """A node executable (a module with main()) run as its own process; use as a context manager."""

    def __init__(self, module: str, domain_id: int, params: dict | None = None, name: str | None = None):
        self.module = module
        self.domain_id = domain_id
        self.params = params or {}
        self.name = name or module.rsplit(".", 1)[-1]
        self.proc: subprocess.Popen | None = None
        LOGS.mkdir(parents=True, exist_ok=True)
        self.log_path = LOGS / f"{self.name}-{domain_id}.log"

    def command(self) -> list[str]:
        cmd = [sys.executable, "-m", self.module]
        if self.params:
            cmd += ["--ros-args"]
            for key, value in self.params.items():
                if isinstance(value, bool):
                    value = "true" if value else "false"
                cmd += ["-p", f"{key}:={value}"]
        return cmd

    def __enter__(self) -> "NodeProcess":
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen(self.command(), env=ros_env(self.domain_id), stdout=self.log,
                                     stderr=subprocess.STDOUT, cwd=ROOT)
        return self

    def alive(self) -> bool:
        return self.proc is not None and self.proc.poll() is None

    def output(self) -> str:
        self.log.flush()
        return self.log_path.read_text()

    def stop(self, sig: int = signal.SIGINT, timeout: float = 10.0) -> int:
        if self.proc is None:
            return 0
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(5)
        return self.proc.returncode

    def __exit__(self, *exc) -> None:
        self.stop()
        self.log.close()


class Probe(Session):
    """A node in the test process, in its own rclpy context on the given domain."""

    spin_period = 0.01

    def __init__(self, domain_id: int, name: str = "test_probe", namespace: str = ""):
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        super().__init__(name, domain_id, namespace)

    def call(self, srv_type, name: str, request, timeout: float = 20.0):
        return super().call(srv_type, name, request, timeout)

"""Test helpers: node processes on an isolated DDS domain, and a probe node in the test process.

Every test that talks DDS starts the real node executables as separate processes, with its own
ROS_DOMAIN_ID and localhost-only discovery, and talks to them from a probe node in its own rclpy
context on the same domain.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

ROOT = Path(__file__).resolve().parents[1]
LOGS = ROOT / "build" / "test-logs"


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


class Probe:
    """A node in the test process, in its own rclpy context on the given domain."""

    def __init__(self, domain_id: int, name: str = "test_probe"):
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin_until(self, predicate, timeout: float) -> bool:
        """Spin until predicate() is true or `timeout` s of wall time have passed."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.01)
        return bool(predicate())

    def call(self, srv_type, name: str, request, timeout: float = 20.0):
        client = self.node.create_client(srv_type, name)
        if not client.wait_for_service(timeout_sec=timeout):
            raise TimeoutError(f"service {name} not available")
        future = client.call_async(request)
        if not self.spin_until(future.done, timeout):
            raise TimeoutError(f"service {name} did not answer in {timeout} s")
        return future.result()

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)

    def __enter__(self) -> "Probe":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

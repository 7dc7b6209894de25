"""A node in its own rclpy context, for a program that talks to a running graph from outside (the
`escher` command's client, a test's probe): spin until something holds, call a service."""
from __future__ import annotations

import time

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor


class SessionError(RuntimeError):
    """A service was not there or did not answer (the message says which)."""


class Session:
    """A context manager; `node` is the rclpy node, spun by `spin_until` every `spin_period` s."""

    spin_period = 0.02       # s of wall time per executor spin
    unavailable = ""         # what to add when a service is not there (a hint for the user)

    def __init__(self, name: str, domain_id: int | None = None):
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin_until(self, predicate, timeout: float) -> bool:
        """Spin until predicate() is true or `timeout` s of wall time have passed; predicate()."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=self.spin_period)
        return bool(predicate())

    def call(self, srv_type, name: str, request, timeout: float = 60.0, on_spin=None):
        """The response of service `name`; SessionError if it is not there or does not answer
        within `timeout` s. `on_spin()` runs while waiting (e.g. to show progress)."""
        client = self.node.create_client(srv_type, name)
        try:
            if not client.wait_for_service(timeout_sec=min(timeout, 60.0)):
                raise SessionError(f"service {name} is not available{self.unavailable}")
            future = client.call_async(request)

            def done() -> bool:
                if on_spin is not None:
                    on_spin()
                return future.done()

            if not self.spin_until(done, timeout):
                raise SessionError(f"service {name} did not answer within {timeout} s")
            return future.result()
        finally:
            self.node.destroy_client(client)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()

"""A node in its own rclpy context, for a program that talks to a running graph from outside (the
`escher` command's client, a test's probe): spin until something holds, call a service."""
from __future__ import annotations

import signal
import threading
import time

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

from escher_core import topics


class SessionError(RuntimeError):
    """A service was not there or did not answer (the message says which)."""


class _Interrupts:
    """Ctrl-C while a call waits, counted by a SIGINT handler instead of raised where it lands.

    The default handler raises KeyboardInterrupt wherever the interpreter is, and inside rclpy's
    take_message pybind11 turns it into a RuntimeError ("Unable to convert call argument"), so the
    first Ctrl-C is only counted here and acted on from the spin loop (`pending`); a second one
    raises KeyboardInterrupt as usual. Off the main thread (no handler can be set) it does nothing."""

    def __init__(self):
        self.count = 0
        self.acted = 0
        self.previous = None

    def _handler(self, signum, frame) -> None:
        self.count += 1
        if self.count > 1:
            raise KeyboardInterrupt

    def pending(self) -> bool:
        """True once for the first Ctrl-C that has not been acted on."""
        if self.count > self.acted:
            self.acted = self.count
            return True
        return False

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            self.previous = signal.signal(signal.SIGINT, self._handler)
        return self

    def __exit__(self, *exc) -> None:
        if self.previous is not None:
            signal.signal(signal.SIGINT, self.previous)


class Session:
    """A context manager; `node` is the rclpy node, spun by `spin_until` every `spin_period` s."""

    spin_period = 0.02       # s of wall time per executor spin
    unavailable = ""         # what to add when a service is not there (a hint for the user)

    def __init__(self, name: str, domain_id: int | None = None, namespace: str = ""):
        """`namespace`: the graph's ("" or "/r1"): relative names and the clock resolve in it."""
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        ns = topics.check_namespace(namespace)
        remap = ["--ros-args", "-r", f"{topics.CLOCK}:={topics.clock(ns)}"] if ns else None
        self.node = rclpy.create_node(name, context=self.context, namespace=ns or None, cli_args=remap)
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

    def call(self, srv_type, name: str, request, timeout: float = 60.0, on_spin=None, on_interrupt=None):
        """The response of service `name`; SessionError if it is not there or does not answer
        within `timeout` s. `on_spin()` runs while waiting (e.g. to show progress). `on_interrupt()`,
        if given, runs on the first Ctrl-C while waiting (e.g. to cancel what was asked), and the
        wait for the answer goes on; a second Ctrl-C ends it."""
        client = self.node.create_client(srv_type, name)
        try:
            if not client.wait_for_service(timeout_sec=min(timeout, 60.0)):
                raise SessionError(f"service {name} is not available{self.unavailable}")
            future = client.call_async(request)
            interrupted = _Interrupts() if on_interrupt is not None else None

            def done() -> bool:
                if interrupted is not None and interrupted.pending():
                    on_interrupt()
                if on_spin is not None:
                    on_spin()
                return future.done()

            if interrupted is None:
                answered = self.spin_until(done, timeout)
            else:
                with interrupted:
                    answered = self.spin_until(done, timeout)
            if not answered:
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

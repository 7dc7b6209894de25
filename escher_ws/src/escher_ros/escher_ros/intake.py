"""Message intake without an executor: an rcl wait set and `take()`.

An rclpy executor costs tens to hundreds of microseconds of Python per callback (it rebuilds a
wait set over every entity of the node each time), too much for five sensor topics at 1 kHz. A
node that must see every sensor message therefore puts those subscriptions in a `TakenByCaller`
group, which the executor never waits on or runs, and takes them itself: `ReadyWaiter.wait()`
blocks until one has a message, `take()` returns it. `IntakeThread` does both on its own thread;
`serialized()` puts the executor's callbacks under the same `CallbackFirstLock` as the thread's work.
"""
from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Callable, Sequence

import rclpy
from rclpy.callback_groups import CallbackGroup
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.node import Node


class TakenByCaller(CallbackGroup):
    """A callback group whose entities the executor leaves alone (never in its wait set, never
    run): their owner takes their messages with `take()`. Their callbacks are never called."""

    def can_execute(self, entity) -> bool:
        return False

    def beginning_execution(self, entity) -> bool:
        return False

    def ending_execution(self, entity) -> None:
        pass


def taken_by_intake(_msg) -> None:
    """The callback of a subscription in a TakenByCaller group: never called (its owner takes)."""


class CallbackFirstLock:
    """The lock between a node's IntakeThread and its executor's callbacks, fair to the callbacks.

    With a plain Lock a backlogged intake thread starves them: it releases and retakes the lock
    without giving up the GIL, so a callback woken by the release finds it taken again. That is
    the case while the sim free-runs (the robot in joint hold: the comms manager does not wait
    for a command), when a motion manager's controller_active could wait seconds of sim time. Here
    a callback (`with lock:`) that is waiting goes before the intake's next message
    (`with lock.intake():`), which waits at most one message's work."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._count = threading.Lock()
        self._waiting = 0           # callbacks waiting for the lock

    def __enter__(self) -> CallbackFirstLock:
        with self._count:
            self._waiting += 1
        try:
            self._lock.acquire()
        finally:
            with self._count:
                self._waiting -= 1
        return self

    def __exit__(self, *_exc) -> None:
        self._lock.release()

    @contextlib.contextmanager
    def intake(self):
        """The intake thread's side: after any waiting callback."""
        while self._waiting:
            time.sleep(50e-6)
        with self._lock:
            yield


def serialized(lock: CallbackFirstLock, callback: Callable) -> Callable:
    """`callback` (a subscription's or service's) run under `lock`: for a node whose tick runs on
    an IntakeThread while the executor serves its other subscriptions and services."""
    def run(*args):
        with lock:
            return callback(*args)
    return run


class ReadyWaiter:
    """An rcl wait set over fixed subscriptions and services: wait() returns as soon as one of them
    has a message or request to take. Far cheaper than an executor spin_once (about 1 ms of Python
    in the comms manager: it rebuilds a wait set over every service, subscription and QoS event of
    the node) and, unlike a sleep-poll, it wakes when the message arrives."""

    def __init__(self, node: Node, subscriptions=(), services=()) -> None:
        self.subscriptions, self.services = list(subscriptions), list(services)
        with node.context.handle:
            self.wait_set = _rclpy.WaitSet(len(self.subscriptions), 0, 0, 0, len(self.services), 0,
                                           node.context.handle)

    def wait(self, timeout: float) -> bool:
        """Block up to `timeout` s (wall time); True if something is ready to take."""
        with contextlib.ExitStack() as handles:
            ws = self.wait_set
            ws.clear_entities()
            for sub in self.subscriptions:
                handles.enter_context(sub.handle)
                ws.add_subscription(sub.handle)
            for srv in self.services:
                handles.enter_context(srv.handle)
                ws.add_service(srv.handle)
            ws.wait(int(timeout * 1e9))
            return bool(ws.get_ready_entities("subscription") or ws.get_ready_entities("service"))

    def destroy(self) -> None:
        self.wait_set.destroy_when_not_in_use()


def take(subscription, raw: bool = False):
    """The next queued message of `subscription`, or None (no executor involved); with `raw`,
    its serialized bytes (no deserialization: about 20-60 us less per sensor message)."""
    with subscription.handle:
        taken = subscription.handle.take_message(subscription.msg_type, raw)
    return None if taken is None else taken[0]


def take_newest(subscription):
    """The newest queued message of `subscription` (the others dropped), or None."""
    msg = None
    while (taken := take(subscription)) is not None:
        msg = taken
    return msg


class IntakeThread:
    """Takes every message of `subscriptions` on its own thread and calls `handle(topic, msg)`.

    The topics are taken in turn, one message each per round, so that messages of the same
    instant from different topics reach `handle` close together even when a backlog has built up.
    An exception in `handle` stops the thread: it is logged as "`name` stopped: ...; `consequence`"
    (unless rclpy is already shut down, which is how a shutdown ends a wait) and passed to
    `on_error(exc)` if given. `raw(topic)`, if given, is asked before each take: True hands
    `handle` the serialized bytes. With `lock`, each `handle` runs under `lock.intake()` (after
    any executor callback waiting for it).
    """

    def __init__(self, node: Node, subscriptions: Sequence, handle: Callable[[str, object], None],
                 on_error: Callable[[BaseException], None] | None = None, name: str = "intake",
                 raw: Callable[[str], bool] | None = None, consequence: str = "",
                 lock: CallbackFirstLock | None = None) -> None:
        self.subscriptions = list(subscriptions)
        self.lock = lock
        self.node, self.name, self.consequence = node, name, consequence
        self.handle, self.on_error = handle, on_error
        self.raw = raw or (lambda _topic: False)
        self.waiter = ReadyWaiter(node, subscriptions=self.subscriptions)
        self.stopping = threading.Event()
        self.thread = threading.Thread(target=self._run, name=name, daemon=True)

    def start(self) -> None:
        self.thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        self.stopping.set()
        self.thread.join(timeout)
        if not self.thread.is_alive():
            self.waiter.destroy()

    def _run(self) -> None:
        try:
            while not self.stopping.is_set():
                if not self.waiter.wait(0.1):
                    continue
                pending = list(self.subscriptions)
                while pending and not self.stopping.is_set():
                    for sub in list(pending):
                        msg = take(sub, self.raw(sub.topic_name))
                        if msg is None:
                            pending.remove(sub)
                            continue
                        if self.lock is None:
                            self.handle(sub.topic_name, msg)
                            continue
                        with self.lock.intake():
                            self.handle(sub.topic_name, msg)
        except BaseException as err:  # noqa: BLE001 - logged here; the owner decides the rest
            if rclpy.ok():
                self.node.get_logger().error(f"{self.name} stopped: {type(err).__name__}: {err}"
                                             + (f"; {self.consequence}" if self.consequence else ""))
            if self.on_error is not None:
                self.on_error(err)

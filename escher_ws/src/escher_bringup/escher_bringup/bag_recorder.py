"""bag_recorder: records chosen topics to a ROS 2 MCAP bag (escher_core.bag.BagWriter).

Parameters: config/bag_recorder.yaml (topics, output, depth, discovery_period, log_time). The
default topics are escher_core.topics.RECORDED, resolved in the recorder's namespace. A topic is
subscribed as soon as a publisher of it appears (checked every discovery_period); each
subscription keeps `depth` messages, so that a slow writer never drops one (the DDS reader
acknowledges samples into this history). log_time "header" stamps a message by its
header.stamp (deterministic in lockstep: the sim tick it belongs to).

log_time "receive" with use_sim_time: the last /clock taken before the message (/clock is taken
in turn with the recorded topics).

Messages are taken as raw CDR and written unchanged: no re-encoding. They are taken in batches
with an rcl wait set and `take()` (escher_ros.intake), not by an executor callback each: at the
demo's topics (7 at 1 kHz, 8 more at 100 Hz and 50 Hz) an executor's cost per callback would keep
the recorder behind (tools/bag_durability.py). Between batches the same thread gives the executor
a turn: discovery, the flush of a quiet bag, the subscriptions' QoS events, parameters. The
publishers' offered QoS are stored per topic. Messages that DDS reports lost (the subscription's
message_lost event, e.g. a sample a keep-last publisher dropped before it could be repaired) are
counted, logged and stored in the bag's custom_data `escher.lost_messages` (JSON {topic: count}).
SIGINT and SIGTERM: take what is still queued, then close the bag (last chunk, summary,
metadata.yaml) and exit 0. The bag is streamed (escher_core.bag.BagWriter): memory stays bounded
however long the recording, and a recorder killed with SIGKILL leaves every chunk but the last
second readable (`escher bag info` / `escher bag estimate` say it was truncated and how much they
recovered).
"""
from __future__ import annotations

import fnmatch
import json
import sys
import threading
import time
from datetime import datetime, timezone

from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.subscription import Subscription
from rosgraph_msgs.msg import Clock as RosClock

from escher_core import messages, topics
from escher_core.bag import BagError, BagWriter, record_qos
from escher_bringup.bag_ros import message_class, stop_on_signals, to_bag_qos, to_rclpy_qos
from escher_ros.intake import ReadyWaiter, taken_by_intake
from escher_ros.node_main import run_node
from escher_ros.parameters import NodeParameters

NODE = topics.BAG_RECORDER
DRAIN_QUIET = 0.3   # s without a message before the bag is closed after a stop signal
DRAIN_MAX = 5.0     # s at most spent draining
BATCH_PERIOD = 0.02      # s: the intake wakes at most this often (a wait costs ~0.1 ms)
SERVICE_PERIOD = 0.1     # s between two executor turns (a turn costs ~1 ms of Python)
SERVICE_CALLBACKS = 3    # callbacks an executor turn runs at most
CLOCK_QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT)  # matches any /clock


class EventsOnly(ReentrantCallbackGroup):
    """The group of the recorded subscriptions: the executor runs their QoS event handlers
    (message lost) but never the subscriptions themselves, whose messages the intake takes."""

    def can_execute(self, entity) -> bool:
        return not isinstance(entity, Subscription)

    def beginning_execution(self, entity) -> bool:
        return not isinstance(entity, Subscription)


class BagRecorder(Node):
    def __init__(self) -> None:
        super().__init__(NODE)
        self.stop = stop_on_signals()        # rclpy runs without its own signal handlers (run_node)
        p = NodeParameters(self).values
        self.patterns = p["topics"] or [topics.absolute(t, self.get_namespace()) for t in topics.RECORDED]
        self.output = p["output"] or "escher_" + datetime.now(timezone.utc).strftime("%Y%m%d_%H%M%S")
        self.depth, period, self.log_time = p["depth"], p["discovery_period"], p["log_time"]
        try:
            self.writer = BagWriter(self.output)
        except BagError as err:      # e.g. the output exists: a bad parameter (exit 2)
            raise ValueError(str(err)) from None
        self.group = EventsOnly()
        self.subscriptions_by_topic: dict[str, object] = {}
        self.handlers: list[tuple] = []   # (subscription, writer of its raw messages), in turn
        self.sim_time = bool(p["use_sim_time"])
        self.sim_now_ns = 0
        if self.sim_time:   # the receipt clock, taken in turn with the messages it times
            self.handlers.append((self.create_subscription(
                RosClock, topics.CLOCK, taken_by_intake, CLOCK_QOS, raw=True,
                callback_group=self.group), self._on_clock))
        self.skipped: set[str] = set()
        self.lost: dict[str, int] = {}
        self.last_message = time.monotonic()
        # discovery (and the flush of a quiet bag) runs on the wall clock: sim time may stand still
        self.create_timer(period, self.discover, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"recording {self.patterns} to {self.writer.path}")
        self.discover()

    def wanted(self, topic: str) -> bool:
        return any(fnmatch.fnmatchcase(topic, p) for p in self.patterns)

    def discover(self) -> None:
        self.flush_if_due()
        for topic, types in self.get_topic_names_and_types():
            if topic in self.subscriptions_by_topic or topic in self.skipped or not self.wanted(topic):
                continue
            publishers = self.get_publishers_info_by_topic(topic)
            if not publishers:
                continue  # only subscribers so far: wait for a publisher and its QoS
            msgtype = types[0]
            try:
                cls = message_class(msgtype)
                offered = [to_bag_qos(p.qos_profile) for p in publishers]
                self.writer.add_topic(topic, msgtype, offered)
            except (ValueError, BagError) as err:
                self.get_logger().error(f"not recording {topic}: {err}")
                self.skipped.add(topic)
                continue
            qos = to_rclpy_qos(record_qos(offered, self.depth))
            events = SubscriptionEventCallbacks(message_lost=self._on_lost(topic))
            stamped = self.log_time == "header" and self._starts_with_header(msgtype)
            sub = self.create_subscription(cls, topic, taken_by_intake, qos, raw=True,
                                           event_callbacks=events, callback_group=self.group)
            self.subscriptions_by_topic[topic] = sub
            self.handlers.append((sub, self._callback(topic, stamped)))
            self.get_logger().info(f"recording {topic} [{msgtype}]")

    def flush_if_due(self) -> None:
        """Chunks on disk at least every flush period (BagWriter), also while no message arrives."""
        self.writer.flush_if_due()

    def _starts_with_header(self, msgtype: str) -> bool:
        fields = self.writer.typestore.fielddefs[msgtype][1]
        return bool(fields) and fields[0][0] == "header" and \
            fields[0][1][1] == "std_msgs/msg/Header"

    def _on_clock(self, data: bytes) -> None:
        """A /clock message (rosgraph_msgs/Clock: a builtin_interfaces/Time first, as a Header)."""
        if len(data) >= 12:
            self.sim_now_ns = max(self.sim_now_ns, messages.cdr_header_stamp_nanoseconds(data))

    def receipt_ns(self) -> int:
        """The log time of a message taken now: the last /clock taken before it (sim time), or
        the ROS clock."""
        return self.sim_now_ns if self.sim_time else self.get_clock().now().nanoseconds

    def _callback(self, topic: str, stamped: bool):
        """The writer of one topic's raw messages: log time from the header stamp or receipt."""
        write = self.writer.write_cdr
        stamp = messages.cdr_header_stamp_nanoseconds

        def on_message(data: bytes) -> None:
            t = stamp(data) if stamped and len(data) >= 12 else 0
            write(topic, t if t > 0 else self.receipt_ns(), data)  # 0: an unstamped message
        return on_message

    def _on_lost(self, topic: str):
        def on_lost(info) -> None:
            self.lost[topic] = self.lost.get(topic, 0) + int(info.total_count_change)
            self.get_logger().warning(f"DDS reports {info.total_count_change} message(s) lost on "
                                      f"{topic} ({self.lost[topic]} so far)")
        return on_lost

    def close(self) -> None:
        self.writer.set_custom_data("escher.lost_messages", json.dumps(self.lost, sort_keys=True))
        self.writer.close()
        counts = ", ".join(f"{t}: {n}" for t, n in sorted(self.writer.counts.items()))
        self.get_logger().info(f"closed {self.writer.path} ({counts or 'no messages'}; "
                               f"lost: {sum(self.lost.values())})")

    def take_ready(self, waiter: ReadyWaiter, handlers: list, timeout: float) -> int:
        """Wait up to timeout s for messages, then take and write every queued one (the topics
        in turn, one message each per round); the number written. handlers: (subscription,
        writer of its raw messages) for the subscriptions of waiter."""
        if not waiter.wait(timeout):
            return 0
        written = 0
        pending = list(handlers)
        while pending:
            for item in list(pending):
                sub, write = item
                with sub.handle:
                    taken = sub.handle.take_message(sub.msg_type, True)
                if taken is None:
                    pending.remove(item)
                    continue
                write(taken[0])
                written += 1
        if written:
            self.last_message = time.monotonic()
        return written

    def intake(self, stop: threading.Event, executor) -> None:
        """Take and write messages until stop is set, then drain what DDS still holds (until
        DRAIN_QUIET s without a message, at most DRAIN_MAX s). Every SERVICE_PERIOD s the
        executor runs what is ready (discovery, QoS events, parameter services); the intake
        wakes at most every BATCH_PERIOD s, so that a wake-up takes many messages at once."""
        waiter, handlers, t_stop, serviced = None, [], None, 0.0
        while True:
            if time.monotonic() - serviced >= SERVICE_PERIOD:
                for _ in range(SERVICE_CALLBACKS):
                    executor.spin_once(timeout_sec=0.0)
                serviced = time.monotonic()
            if len(handlers) != len(self.handlers):  # discovery subscribed to a new topic
                handlers = list(self.handlers)
                if waiter is not None:
                    waiter.destroy()
                waiter = ReadyWaiter(self, subscriptions=[sub for sub, _ in handlers])
            if stop.is_set() and t_stop is None:
                t_stop = self.last_message = time.monotonic()
            if t_stop is not None and (time.monotonic() - self.last_message >= DRAIN_QUIET
                                       or time.monotonic() - t_stop >= DRAIN_MAX):
                break
            woke = time.monotonic()
            if handlers:
                self.take_ready(waiter, handlers, SERVICE_PERIOD)
            rest = BATCH_PERIOD - (time.monotonic() - woke)
            if rest > 0:
                stop.wait(rest)
        if waiter is not None:
            waiter.destroy()

    def spin(self, executor) -> None:
        """Record until SIGINT or SIGTERM; then take what DDS already holds, until quiet; close."""
        try:
            self.intake(self.stop, executor)
        finally:
            self.close()


def main(argv: list[str] | None = None) -> int:
    return run_node(NODE, BagRecorder, argv, signals=False, spin=lambda node, executor: node.spin(executor))


if __name__ == "__main__":
    sys.exit(main())

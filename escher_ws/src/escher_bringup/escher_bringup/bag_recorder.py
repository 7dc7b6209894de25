"""bag_recorder: records chosen topics to a ROS 2 MCAP bag (escher_core.bag.BagWriter).

Parameters
- topics (string[]): topic names or fnmatch patterns ('/ground_truth/*'); default DEFAULT_TOPICS.
  A topic is subscribed as soon as a publisher of it appears (checked every discovery_period).
- output (string): the bag directory to create (must not exist); default escher_<UTC time>.
- depth (int, default 10000): keep-last history of each subscription, so that a slow writer never
  drops a message (the DDS reader acknowledges samples into this history).
- discovery_period (float, s, default 0.2): wall-clock period of the topic discovery.

- log_time (string, default "receive"): "receive" = this node's ROS clock at receipt (sim time
  with use_sim_time:=true, as the graph runs: the last /clock taken before the message, since
  /clock is taken in turn with the recorded topics; wall time otherwise), the rosbag2 convention;
  "header" = the message's header.stamp for types whose first field is a std_msgs/Header
  (deterministic in lockstep: the sim tick the message belongs to), receipt time for the others
  and for messages with a zero stamp.

Messages are taken as raw CDR and written unchanged: no re-encoding. They are taken in batches
with an rcl wait set and `take()` (escher_ros.intake), not by an executor callback each: at the
demo's topics (7 at 1 kHz, 8 more at 100 Hz and 50 Hz) an executor's cost per callback would keep
the recorder behind (tools/bag_durability.py). Between batches the same thread gives the executor
a turn: discovery, the flush of a quiet bag, the subscriptions' QoS events, parameters. The
publishers' offered QoS are
stored per topic. Messages that DDS reports lost (the subscription's message_lost event, e.g. a
sample a keep-last publisher dropped before it could be repaired) are counted, logged and stored
in the bag's custom_data `escher.lost_messages` (JSON {topic: count}). SIGINT and SIGTERM: take
what is still queued, then close the bag (last chunk, summary, metadata.yaml) and exit 0.
The bag is streamed (escher_core.bag.BagWriter): memory stays bounded however long the recording,
and a recorder killed with SIGKILL leaves every chunk but the last second readable
(`escher bag info` / `escher bag estimate` say it was truncated and how much they recovered).
"""
from __future__ import annotations

import fnmatch
import json
import struct
import sys
import threading
import time
from datetime import datetime, timezone

import rclpy
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rclpy.subscription import Subscription
from rosgraph_msgs.msg import Clock as RosClock

from escher_core import topics
from escher_core.bag import BagError, BagWriter, record_qos
from escher_bringup.bag_ros import message_class, stop_on_signals, to_bag_qos, to_rclpy_qos
from escher_ros.intake import ReadyWaiter, taken_by_intake
from escher_ros.transport import use_escher_profile

DEFAULT_TOPICS = [
    "/joint_states", "/left_ankle_ft/wrench", "/right_ankle_ft/wrench", "/pelvis_imu/imu",
    "/pelvis/odom", "/comms_manager/effort_commands", "/motion_manager/state",
    "/momentum_controller/status", "/friction_estimator/progress", "/friction_estimator/result",
    "/ground_truth/*",
]
LOG_TIMES = ("receive", "header")
DRAIN_QUIET = 0.3   # s without a message before the bag is closed after a stop signal
DRAIN_MAX = 5.0     # s at most spent draining
BATCH_PERIOD = 0.02      # s: the intake wakes at most this often (a wait costs ~0.1 ms)
SERVICE_PERIOD = 0.1     # s between two executor turns (a turn costs ~1 ms of Python)
SERVICE_CALLBACKS = 3    # callbacks an executor turn runs at most
CLOCK_QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT)  # matches any /clock


def cdr_stamp_ns(data: bytes) -> int:
    """The builtin_interfaces/Time that starts a CDR message (a Header's stamp, a Clock), ns; 0
    for a message too short to hold one."""
    if len(data) < 12:
        return 0
    # CDR: 4-byte encapsulation (byte 1: little endian), then int32 sec, uint32 nanosec
    sec, nsec = struct.unpack_from("<iI" if data[1] else ">iI", data, 4)
    return sec * 1_000_000_000 + nsec


class EventsOnly(ReentrantCallbackGroup):
    """The group of the recorded subscriptions: the executor runs their QoS event handlers
    (message lost) but never the subscriptions themselves, whose messages the intake takes."""

    def can_execute(self, entity) -> bool:
        return not isinstance(entity, Subscription)

    def beginning_execution(self, entity) -> bool:
        return not isinstance(entity, Subscription)


class BagRecorder(Node):
    def __init__(self) -> None:
        super().__init__("bag_recorder")
        self.patterns = list(self.declare_parameter("topics", DEFAULT_TOPICS).value)
        default_out = "escher_" + datetime.now(timezone.utc).strftime("%Y%m%d_%H%M%S")
        self.output = self.declare_parameter("output", default_out).value
        self.depth = int(self.declare_parameter("depth", 10000).value)
        period = float(self.declare_parameter("discovery_period", 0.2).value)
        self.log_time = self.declare_parameter("log_time", "receive").value
        if self.log_time not in LOG_TIMES:
            raise BagError(f"parameter log_time is {self.log_time!r}; accepted: "
                           + ", ".join(LOG_TIMES))
        if not self.patterns:
            raise BagError("parameter topics is empty: give at least one topic or pattern")
        if self.depth < 1:
            raise BagError(f"parameter depth must be >= 1, got {self.depth}")
        self.writer = BagWriter(self.output)
        self.group = EventsOnly()
        self.subscriptions_by_topic: dict[str, object] = {}
        self.handlers: list[tuple] = []   # (subscription, writer of its raw messages), in turn
        self.sim_time = bool(self.get_parameter("use_sim_time").value)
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

    def _starts_with_header(self, msgtype: str) -> bool:
        fields = self.writer.typestore.fielddefs[msgtype][1]
        return bool(fields) and fields[0][0] == "header" and \
            fields[0][1][1] == "std_msgs/msg/Header"

    def _on_clock(self, data: bytes) -> None:
        """A /clock message (rosgraph_msgs/Clock: a builtin_interfaces/Time first)."""
        self.sim_now_ns = max(self.sim_now_ns, cdr_stamp_ns(data))

    def receipt_ns(self) -> int:
        """The log time of a message taken now: the last /clock taken before it (sim time), or
        the ROS clock."""
        return self.sim_now_ns if self.sim_time else self.get_clock().now().nanoseconds

    def _callback(self, topic: str, stamped: bool):
        """The writer of one topic's raw messages: log time from the header stamp or receipt."""
        write = self.writer.write_cdr

        def on_message(data: bytes) -> None:
            t = cdr_stamp_ns(data) if stamped else 0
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


def main(argv: list[str] | None = None) -> int:
    use_escher_profile()
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    stop = stop_on_signals()
    try:
        node = BagRecorder()
    except BagError as err:
        print(f"bag_recorder: error: {err}", file=sys.stderr)
        rclpy.try_shutdown()
        return 1
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        node.intake(stop, executor)
    finally:
        node.close()
        executor.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())

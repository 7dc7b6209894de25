"""bag_recorder: records chosen topics to a ROS 2 MCAP bag (escher_core.bag.BagWriter).

Parameters
- topics (string[]): topic names or fnmatch patterns ('/ground_truth/*'); default DEFAULT_TOPICS.
  A topic is subscribed as soon as a publisher of it appears (checked every discovery_period).
- output (string): the bag directory to create (must not exist); default escher_<UTC time>.
- depth (int, default 10000): keep-last history of each subscription, so that a slow writer never
  drops a message (the DDS reader acknowledges samples into this history).
- discovery_period (float, s, default 0.2): wall-clock period of the topic discovery.

- log_time (string, default "receive"): "receive" = this node's ROS clock at receipt (sim time
  with use_sim_time:=true, as the graph runs; wall time otherwise), the rosbag2 convention;
  "header" = the message's header.stamp for types whose first field is a std_msgs/Header
  (deterministic in lockstep: the sim tick the message belongs to), receipt time for the others
  and for messages with a zero stamp.

Messages are taken as raw CDR (subscription raw=True) and written unchanged: no re-encoding. The publishers' offered QoS are
stored per topic. Messages that DDS reports lost (the subscription's message_lost event, e.g. a
sample a keep-last publisher dropped before it could be repaired) are counted, logged and stored
in the bag's custom_data `escher.lost_messages` (JSON {topic: count}). SIGINT and SIGTERM: take
what is still queued, then close the bag (index, summary, metadata.yaml, CRCs) and exit 0.
"""
from __future__ import annotations

import fnmatch
import json
import struct
import sys
import time
from datetime import datetime, timezone

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from escher_core.bag import BagError, BagWriter, record_qos
from escher_bringup.bag_ros import message_class, stop_on_signals, to_bag_qos, to_rclpy_qos

DEFAULT_TOPICS = [
    "/joint_states", "/left_ankle_ft/wrench", "/right_ankle_ft/wrench", "/pelvis_imu/imu",
    "/pelvis/odom", "/comms_manager/effort_commands", "/motion_manager/state",
    "/momentum_controller/status", "/friction_estimator/progress", "/friction_estimator/result",
    "/ground_truth/*",
]
LOG_TIMES = ("receive", "header")
DRAIN_QUIET = 0.3   # s without a message before the bag is closed after a stop signal
DRAIN_MAX = 5.0     # s at most spent draining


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
        self.subscriptions_by_topic: dict[str, object] = {}
        self.skipped: set[str] = set()
        self.lost: dict[str, int] = {}
        self.last_message = time.monotonic()
        # discovery runs on the wall clock: sim time may stand still
        self.create_timer(period, self.discover, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f"recording {self.patterns} to {self.writer.path}")
        self.discover()

    def wanted(self, topic: str) -> bool:
        return any(fnmatch.fnmatchcase(topic, p) for p in self.patterns)

    def discover(self) -> None:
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
            self.subscriptions_by_topic[topic] = self.create_subscription(
                cls, topic, self._callback(topic, stamped), qos, raw=True, event_callbacks=events)
            self.get_logger().info(f"recording {topic} [{msgtype}]")

    def _starts_with_header(self, msgtype: str) -> bool:
        fields = self.writer.typestore.fielddefs[msgtype][1]
        return bool(fields) and fields[0][0] == "header" and \
            fields[0][1][1] == "std_msgs/msg/Header"

    def _callback(self, topic: str, stamped: bool):
        write = self.writer.write_cdr
        clock = self.get_clock()

        def on_message(data: bytes) -> None:
            if stamped and len(data) >= 12:
                # CDR: 4-byte encapsulation, then Header.stamp = int32 sec, uint32 nanosec
                sec, nsec = struct.unpack_from("<iI" if data[1] else ">iI", data, 4)
                t = sec * 1_000_000_000 + nsec
                if t <= 0:  # an unstamped message: its receipt time
                    t = clock.now().nanoseconds
            else:
                t = clock.now().nanoseconds
            write(topic, t, data)
            self.last_message = time.monotonic()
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
        while not stop.is_set():
            executor.spin_once(timeout_sec=0.1)
        # drain: take what DDS already holds, until quiet
        t_stop = time.monotonic()
        node.last_message = t_stop
        while (time.monotonic() - node.last_message < DRAIN_QUIET
               and time.monotonic() - t_stop < DRAIN_MAX):
            executor.spin_once(timeout_sec=0.05)
    finally:
        node.close()
        executor.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())

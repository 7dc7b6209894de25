"""bag_recorder: records chosen topics to a ROS 2 MCAP bag (escher_core.bag.BagWriter).

Parameters: config/bag_recorder.yaml (topics, output, depth, discovery_period, log_time). The
default topics are escher_core.topics.RECORDED, resolved in the recorder's namespace. A topic is
subscribed as soon as a publisher of it appears (checked every discovery_period); each
subscription keeps `depth` messages, so that a slow writer never drops one (the DDS reader
acknowledges samples into this history). log_time "header" stamps a message by its
header.stamp (deterministic in lockstep: the sim tick it belongs to).

Messages are taken as raw CDR (subscription raw=True) and written unchanged: no re-encoding. The publishers' offered QoS are
stored per topic. Messages that DDS reports lost (the subscription's message_lost event, e.g. a
sample a keep-last publisher dropped before it could be repaired) are counted, logged and stored
in the bag's custom_data `escher.lost_messages` (JSON {topic: count}). SIGINT and SIGTERM: take
what is still queued, then close the bag (index, summary, metadata.yaml, CRCs) and exit 0.
"""
from __future__ import annotations

import fnmatch
import json
import sys
import time
from datetime import datetime, timezone

from rclpy.clock import Clock, ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node

from escher_core import messages, topics
from escher_core.bag import BagError, BagWriter, record_qos
from escher_bringup.bag_ros import message_class, stop_on_signals, to_bag_qos, to_rclpy_qos
from escher_ros.node_main import run_node
from escher_ros.parameters import NodeParameters

NODE = topics.BAG_RECORDER
DRAIN_QUIET = 0.3   # s without a message before the bag is closed after a stop signal
DRAIN_MAX = 5.0     # s at most spent draining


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
                t = messages.cdr_header_stamp_nanoseconds(data)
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


    def spin(self, executor) -> None:
        """Record until SIGINT or SIGTERM; then take what DDS already holds, until quiet; close."""
        try:
            while not self.stop.is_set():
                executor.spin_once(timeout_sec=0.1)
            t_stop = time.monotonic()
            self.last_message = t_stop
            while (time.monotonic() - self.last_message < DRAIN_QUIET
                   and time.monotonic() - t_stop < DRAIN_MAX):
                executor.spin_once(timeout_sec=0.05)
        finally:
            self.close()


def main(argv: list[str] | None = None) -> int:
    return run_node(NODE, BagRecorder, argv, signals=False, spin=lambda node, executor: node.spin(executor))


if __name__ == "__main__":
    sys.exit(main())

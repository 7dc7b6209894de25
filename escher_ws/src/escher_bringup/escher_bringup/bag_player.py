"""bag_player: publishes a bag's messages with their recorded timing, and /clock from the bag's
log times, so that nodes with use_sim_time run on the replay.

Parameters
- bag (string, required): rosbag2 directory or .mcap file.
- rate (float, default 1.0): playback speed factor (2.0 = twice as fast).
- start_offset (float, s, default 0.0): start this long after the bag's first message.
- duration (float, s, default 0.0 = to the end): how much bag time to play.
- topics (string[], default [] = all): topic names or fnmatch patterns to play.
- loop (bool, default false): start again at the end (the /clock jumps back).
- start_paused (bool, default false): wait for ~/resume (std_srvs/Trigger) before the first
  message; ~/pause (Trigger) pauses again.
- delay (float, s, default 0.5): wall time to wait after start-up (discovery) before playing.
- wait_for_subscribers (bool, default false): before the first message, also wait until every
  played topic has a matched subscriber (DDS discovery is asynchronous: a node that must see the
  replay from its first message, such as a friction_estimator scheduled on a recorded start
  tick, would otherwise miss what is published before it matched).
- publish_clock (bool, default true; a recorded /clock is then not replayed), clock_period (float, s of wall time, default 0.01): /clock is
  published before every message whose log time is newer, and every clock_period while waiting.
- exit_when_done (bool, default true): exit 0 after the last message (when not looping).
- qos_depth (int, default 10000): keep-last depth of the replayed volatile topics (10 s at 1 kHz:
  a reliable subscriber that falls behind a fast replay loses nothing while its backlog is shorter).
- ack_timeout (float, s of wall time, default 30.0): at the end, how long to wait for reliable
  subscribers to take every message before the publishers go away.

Messages are published as recorded (raw CDR, no re-encoding). Each topic is offered with the QoS
from its recorded offered_qos_profiles (escher_core.bag.replay_qos): transient-local topics are
replayed transient local.
"""
from __future__ import annotations

import sys
import threading
import time

import rclpy
from rclpy.duration import Duration
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger

from escher_core.bag import BagError, BagReader, Pacer, playback_window, replay_qos
from escher_bringup.bag_ros import message_class, stop_on_signals, to_rclpy_qos
from escher_ros.transport import use_escher_profile


class BagPlayer(Node):
    def __init__(self, stop: threading.Event) -> None:
        super().__init__("bag_player")
        p = self.declare_parameter
        path = p("bag", "").value
        self.rate = float(p("rate", 1.0).value)
        self.start_offset = float(p("start_offset", 0.0).value)
        self.duration = float(p("duration", 0.0).value)
        topics = list(p("topics", [""]).value)
        self.loop = bool(p("loop", False).value)
        start_paused = bool(p("start_paused", False).value)
        self.delay = float(p("delay", 0.5).value)
        self.publish_clock = bool(p("publish_clock", True).value)
        self.clock_period = float(p("clock_period", 0.01).value)
        self.exit_when_done = bool(p("exit_when_done", True).value)
        self.wait_for_subscribers = bool(p("wait_for_subscribers", False).value)
        qos_depth = int(p("qos_depth", 10000).value)
        self.ack_timeout = float(p("ack_timeout", 30.0).value)
        self.stop = stop
        if not path:
            raise BagError("parameter bag is empty: give a rosbag2 directory or .mcap file")
        if not self.rate > 0.0:
            raise BagError(f"parameter rate must be > 0 (1.0 = recorded speed), got {self.rate}")
        if qos_depth < 1:
            raise BagError(f"parameter qos_depth must be >= 1, got {qos_depth}")
        if not self.ack_timeout >= 0.0:
            raise BagError(f"parameter ack_timeout must be >= 0 s, got {self.ack_timeout}")
        if self.clock_period <= 0.0:
            raise BagError(f"parameter clock_period must be > 0 s, got {self.clock_period}")
        self.reader = BagReader(path)
        info = self.reader.info()
        try:
            self.window = playback_window(info, self.start_offset, self.duration)
        except ValueError as err:
            raise BagError(f"bag {self.reader.path}: {err}") from None
        self.topics = [t for t in topics if t] or None
        selected = set(self.reader.topics_matching(self.topics))
        self.publishers_by_topic = {}
        for name, topic in info.topics.items():
            if name not in selected:
                continue
            if name == "/clock" and self.publish_clock:
                self.get_logger().info("not replaying the recorded /clock: publishing /clock "
                                       "from the log times (publish_clock:=false to replay it)")
                continue
            try:
                cls = message_class(topic.msgtype)
            except ValueError as err:
                self.get_logger().error(f"not playing {name}: {err}")
                continue
            qos = to_rclpy_qos(replay_qos(topic.offered_qos, qos_depth))
            self.publishers_by_topic[name] = self.create_publisher(cls, name, qos)
        self.play_topics = sorted(self.publishers_by_topic)
        self.clock_pub = self.create_publisher(
            Clock, "/clock", QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.resume_event = threading.Event()
        if not start_paused:
            self.resume_event.set()
        self.create_service(Trigger, "~/resume", self.on_resume)
        self.create_service(Trigger, "~/pause", self.on_pause)
        self.pacer: Pacer | None = None
        self.published = 0
        self.failed = False
        self.lock = threading.Lock()
        self.get_logger().info(
            f"playing {len(self.play_topics)} topics of {self.reader.path} at rate {self.rate}"
            + (" (paused: call ~/resume)" if start_paused else ""))

    def on_resume(self, _req, resp):
        with self.lock:
            if self.pacer is not None:
                self.pacer.resume(time.monotonic())
            self.resume_event.set()
        resp.success, resp.message = True, "playing"
        return resp

    def on_pause(self, _req, resp):
        with self.lock:
            if self.pacer is not None:
                self.pacer.pause(time.monotonic())
            self.resume_event.clear()
        resp.success, resp.message = True, "paused"
        return resp

    def _publish_clock(self, t_ns: int) -> None:
        msg = Clock()
        msg.clock.sec, msg.clock.nanosec = divmod(int(t_ns), 1_000_000_000)
        self.clock_pub.publish(msg)

    def _wait_until(self, t_ns: int) -> bool:
        """Sleep until the message at bag time t_ns is due, publishing /clock meanwhile;
        False when stopped."""
        while not self.stop.is_set():
            if not self.resume_event.is_set():
                self.resume_event.wait(self.clock_period)
                continue
            with self.lock:
                left = self.pacer.due(t_ns) - time.monotonic()
            if left <= 0.0:
                return True
            time.sleep(min(left, self.clock_period))
            if self.publish_clock and left > self.clock_period:
                with self.lock:
                    self._publish_clock(min(self.pacer.bag_time(time.monotonic()), t_ns))
        return False

    def play(self) -> None:
        """Playback thread: the window once (or looping); then stops the node if exit_when_done."""
        try:
            self._play()
            self.get_logger().info(f"done: published {self.published} messages")
        except BagError as err:
            self.get_logger().error(str(err))
            self.failed = True
        except Exception as err:  # never leave the node running without its playback
            self.get_logger().error(f"playback failed: {type(err).__name__}: {err}")
            self.failed = True
            self.stop.set()
        if self.failed or (self.exit_when_done and not self.loop):
            self.stop.set()

    def _wait_for_subscribers(self) -> bool:
        """Until every played topic has a matched subscriber; False when stopped."""
        last_report = time.monotonic()
        while not self.stop.is_set():
            unmatched = [t for t, pub in self.publishers_by_topic.items() if pub.get_subscription_count() == 0]
            if not unmatched:
                return True
            if time.monotonic() - last_report > 5.0:
                self.get_logger().info(f"waiting for subscribers of {', '.join(unmatched)}")
                last_report = time.monotonic()
            self.stop.wait(0.05)
        return False

    def _play(self) -> None:
        if self.stop.wait(self.delay):
            return
        if self.wait_for_subscribers and not self._wait_for_subscribers():
            return
        while not self.stop.is_set():
            self.resume_event.wait()
            if self.stop.is_set():
                return
            with self.lock:
                self.pacer = Pacer(self.rate, self.window.start_ns, time.monotonic())
                if not self.resume_event.is_set():
                    self.pacer.pause(time.monotonic())
            last_clock = -1
            for topic, stamp, data in self.reader.messages(
                    self.play_topics, self.window.start_ns, self.window.stop_ns, raw=True):
                if not self._wait_until(stamp):
                    return
                if self.publish_clock and stamp > last_clock:
                    self._publish_clock(stamp)
                    last_clock = stamp
                self.publishers_by_topic[topic].publish(bytes(data))
                self.published += 1
            if not self.loop:
                return


def main(argv: list[str] | None = None) -> int:
    use_escher_profile()
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    stop = stop_on_signals()
    try:
        node = BagPlayer(stop)
    except BagError as err:
        print(f"bag_player: error: {err}", file=sys.stderr)
        rclpy.try_shutdown()
        return 1
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    worker = threading.Thread(target=node.play, name="bag_player", daemon=True)
    worker.start()
    try:
        while not stop.is_set():
            executor.spin_once(timeout_sec=0.05)
    finally:
        stop.set()
        node.resume_event.set()  # release a paused playback thread
        worker.join(timeout=2.0)
        # let reliable subscribers take the last samples before the publishers go away: a
        # subscriber working off a backlog (a replay faster than it can process) would lose it
        deadline = time.monotonic() + node.ack_timeout
        for topic, pub in node.publishers_by_topic.items():
            left = max(0.0, deadline - time.monotonic())
            if not pub.wait_for_all_acked(Duration(seconds=left)):
                node.get_logger().warn(f"{topic}: a subscriber had not taken every message after "
                                       f"{node.ack_timeout:.0f} s; unacknowledged messages are lost")
        node.reader.close()
        executor.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown()
    return 1 if node.failed else 0


if __name__ == "__main__":
    sys.exit(main())

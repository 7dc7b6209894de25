"""bag_player: publishes a bag's messages with their recorded timing, and /clock from the bag's
log times, so that nodes with use_sim_time run on the replay.

Parameters: config/bag_player.yaml (bag, rate, start_offset, duration, topics, loop,
start_paused, delay, wait_for_subscribers, publish_clock, clock_period, exit_when_done,
qos_depth, ack_timeout). With start_paused it waits for ~/resume (std_srvs/Trigger); ~/pause
pauses again. wait_for_subscribers: DDS discovery is asynchronous, so a node that must see the
replay from its first message (a friction_estimator scheduled on a recorded start tick) would
otherwise miss what is published before it matched. /clock is published before every message
whose log time is newer, and every clock_period while waiting; a recorded /clock is then not
replayed. qos_depth: a reliable subscriber that falls behind a fast replay loses nothing while
its backlog is shorter. At the end, reliable subscribers get ack_timeout s to take every message.
A bag recorded with an older wire is replayed as today's (escher_core.bag.legacy).

Messages are published as recorded (raw CDR, no re-encoding). Each topic is offered with the QoS
from its recorded offered_qos_profiles (escher_core.bag.replay_qos): transient-local topics are
replayed transient local.
"""
from __future__ import annotations

import sys
import threading
import time

from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger

from escher_core import topics
from escher_core.bag import BagError, BagReader, Pacer, playback_window, replay_qos
from escher_bringup.bag_ros import message_class, stop_on_signals, to_rclpy_qos
from escher_ros.conversions import time_from_ns
from escher_ros.node_main import run_node
from escher_ros.parameters import NodeParameters

NODE = topics.BAG_PLAYER


class BagPlayer(Node):
    def __init__(self) -> None:
        super().__init__(NODE)
        self.stop = stop_on_signals()        # rclpy runs without its own signal handlers (run_node)
        p = NodeParameters(self).values
        self.rate, self.start_offset, self.duration = p["rate"], p["start_offset"], p["duration"]
        self.loop, self.delay, self.publish_clock = p["loop"], p["delay"], p["publish_clock"]
        self.clock_period, self.exit_when_done = p["clock_period"], p["exit_when_done"]
        self.wait_for_subscribers, self.ack_timeout = p["wait_for_subscribers"], p["ack_timeout"]
        if not p["bag"]:
            raise ValueError("parameter bag is empty: give a rosbag2 directory or .mcap file")
        try:                                 # a bag that cannot be played is a bad parameter (exit 2)
            self.reader = BagReader(p["bag"])
            info = self.reader.info()
            self.window = playback_window(info, self.start_offset, self.duration)
            self.topics = [t for t in p["topics"] if t] or None
            selected = set(self.reader.topics_matching(self.topics))
        except (BagError, ValueError) as err:
            raise ValueError(str(err)) from None
        qos_depth = p["qos_depth"]
        start_paused = p["start_paused"]
        self.publishers_by_topic = {}
        for name, topic in info.topics.items():
            if name not in selected:
                continue
            if name == topics.CLOCK and self.publish_clock:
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
            Clock, topics.CLOCK, QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.resume_event = threading.Event()
        if not start_paused:
            self.resume_event.set()
        self.create_service(Trigger, topics.private(NODE, topics.PLAYER_RESUME), self.on_resume)
        self.create_service(Trigger, topics.private(NODE, topics.PLAYER_PAUSE), self.on_pause)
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
        self.clock_pub.publish(Clock(clock=time_from_ns(t_ns)))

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


    def spin(self, executor) -> int:
        """Play on a thread until done or stopped (SIGINT, SIGTERM); 1 if the playback failed."""
        worker = threading.Thread(target=self.play, name="bag_player", daemon=True)
        worker.start()
        try:
            while not self.stop.is_set():
                executor.spin_once(timeout_sec=0.05)
        finally:
            self.stop.set()
            self.resume_event.set()  # release a paused playback thread
            worker.join(timeout=2.0)
            # let reliable subscribers take the last samples before the publishers go away: a
            # subscriber working off a backlog (a replay faster than it can process) would lose it
            deadline = time.monotonic() + self.ack_timeout
            for topic, pub in self.publishers_by_topic.items():
                left = max(0.0, deadline - time.monotonic())
                if not pub.wait_for_all_acked(Duration(seconds=left)):
                    self.get_logger().warn(f"{topic}: a subscriber had not taken every message after "
                                           f"{self.ack_timeout:.0f} s; unacknowledged messages are lost")
            self.reader.close()
        return 1 if self.failed else 0


def main(argv: list[str] | None = None) -> int:
    return run_node(NODE, BagPlayer, argv, signals=False, spin=lambda node, executor: node.spin(executor))


if __name__ == "__main__":
    sys.exit(main())

"""Benchmark: the real-time factor of the whole graph (comms manager, momentum controller, motion
manager, friction estimator as separate processes, lockstep, box scenario, robot standing).

    .venv/bin/python tools/bench_graph.py [--seconds 20] [--windows 3] [--domain 91]

After the controller has taken over (sim time past --warmup s), it measures windows of --seconds
of wall time: the sim time the comms manager advanced (from /clock, taken on a wait-set thread so
the probe itself costs little) and the CPU time each node process used. Prints, per window and as
medians, the real-time factor and each node's CPU milliseconds per sim tick (1 kHz).
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import threading
import time
from pathlib import Path

import rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_lockstep import cpu_seconds  # noqa: E402

from escher_bringup.commands.launch import graph_nodes  # noqa: E402
from escher_bringup.graph import Graph  # noqa: E402
from escher_ros.intake import IntakeThread, TakenByCaller  # noqa: E402

from escher_core import messages, topics  # noqa: E402


class SimClock:
    """The newest /clock (s), taken on its own thread."""

    def __init__(self, node: Node) -> None:
        self.t = 0.0
        self.lock = threading.Lock()
        sub = node.create_subscription(Clock, topics.CLOCK, lambda _m: None,
                                       QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE),
                                       callback_group=TakenByCaller())
        self.intake = IntakeThread(node, [sub], self.on_clock, name="clock intake")
        self.intake.start()

    def on_clock(self, _topic: str, msg: Clock) -> None:
        with self.lock:
            self.t = messages.time_seconds(msg.clock)

    def now(self) -> float:
        with self.lock:
            return self.t


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=20.0, help="wall time per window (default 20)")
    ap.add_argument("--windows", type=int, default=3, help="measurement windows (default 3)")
    ap.add_argument("--warmup", type=float, default=4.0, help="sim time before measuring (default 4 s)")
    ap.add_argument("--domain", type=int, default=91, help="ROS_DOMAIN_ID of the benchmark graph")
    args = ap.parse_args()
    env = dict(os.environ, ROS_DOMAIN_ID=str(args.domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    env.pop("ROS_LOCALHOST_ONLY", None)
    os.environ.update(ROS_DOMAIN_ID=str(args.domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    os.environ.pop("ROS_LOCALHOST_ONLY", None)
    rclpy.init()
    node = Node("bench_graph")
    clock = SimClock(node)
    with Graph(graph_nodes("box"), env=env) as graph:
        deadline = time.monotonic() + 180.0
        while clock.now() < args.warmup:
            if graph.dead() or time.monotonic() > deadline:
                print(f"the graph did not reach {args.warmup} s of sim time: {graph.dead() or 'too slow'}",
                      file=sys.stderr)
                return 1
            time.sleep(0.2)
        pids = {name: proc.pid for name, proc in graph.procs.items()}
        rtfs, cpu = [], {name: [] for name in pids}
        for w in range(args.windows):
            t0, wall0 = clock.now(), time.monotonic()
            c0 = {name: cpu_seconds(pid) for name, pid in pids.items()}
            time.sleep(args.seconds)
            t1, wall1 = clock.now(), time.monotonic()
            ticks = max(1.0, (t1 - t0) * 1000.0)
            rtfs.append((t1 - t0) / (wall1 - wall0))
            line = [f"window {w + 1}: real-time factor {rtfs[-1]:.3f} ({t1 - t0:.2f} s sim in {wall1 - wall0:.1f} s)"]
            for name, pid in pids.items():
                cpu[name].append((cpu_seconds(pid) - c0[name]) / ticks * 1e3)
                line.append(f"{name} {cpu[name][-1]:.2f}")
            print(line[0] + "; CPU ms/tick: " + ", ".join(line[1:]), flush=True)
        if graph.dead():
            print(f"nodes exited during the benchmark: {graph.dead()}", file=sys.stderr)
            return 1
    clock.intake.stop()
    node.destroy_node()
    rclpy.shutdown()
    print(f"median real-time factor {statistics.median(rtfs):.3f} over {args.windows} windows of {args.seconds:.0f} s")
    print("median CPU ms per sim tick: " + ", ".join(f"{n} {statistics.median(v):.2f}" for n, v in cpu.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())

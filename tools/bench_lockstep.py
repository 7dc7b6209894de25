"""Benchmark: the comms manager in lockstep with one external controller process answering each tick.

    .venv/bin/python tools/bench_lockstep.py [--seconds 10] [--executor]

The comms manager runs as its own process (1 kHz physics, 1 kHz control); this process answers
every /joint_states with a joint-PD effort command stamped with that tick (the same stand-prep PD
the comms manager uses in joint hold), so every physics step waits for a command that crossed DDS.
By default the controller blocks on its /joint_states subscription (a wait set, as the comms
manager waits for commands); --executor answers from an rclpy executor callback instead, as the
momentum controller node does (about 0.3 ms more CPU per tick on this machine).
Prints the real-time factor, the median / p99 tick period (wall time between joint states) and
the CPU time per tick of both processes (less sensitive than wall time to a loaded machine).
BENCH_COMMS_PREFIX="-m cProfile -o /tmp/comms.prof" profiles the comms manager.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

import numpy as np
import rclpy
from escher_comms.hardware import EscherWorld
from escher_ros.conversions import float_array
from escher_ros.intake import ReadyWaiter, take
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from escher_core import messages, topics


def cpu_seconds(pid: int) -> float:
    """User + system CPU time (s) of process `pid` so far (Linux /proc)."""
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="sim seconds to measure")
    parser.add_argument("--executor", action="store_true",
                        help="answer from an rclpy executor callback (as the momentum controller node)")
    args = parser.parse_args()
    domain = 97
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    world = EscherWorld("standing")          # only for the PD gains and the stand-prep target
    kp, kd, target = world.hold.kp, world.hold.kd, world.hold.target
    names = list(world.joint_names)
    world.close()
    comms = subprocess.Popen([sys.executable, *os.environ.get("BENCH_COMMS_PREFIX", "").split(),
                              "-m", "escher_comms.comms_manager", "--ros-args", "-p", "scenario:=standing"],
                             env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.environ.update(ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    rclpy.init()
    node = rclpy.create_node("bench_controller")
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    pub = node.create_publisher(JointState, topics.EFFORT_COMMANDS, qos)
    arrivals: list[tuple[float, float]] = []   # (wall, sim)
    cpu = {}                                     # when -> (comms, controller) CPU time, s
    cmd = JointState(name=names)

    def answer(msg: JointState) -> None:
        q, qd = np.asarray(msg.position), np.asarray(msg.velocity)
        cmd.effort = float_array(kp * (target - q) - kd * qd)
        cmd.header.stamp = msg.header.stamp
        pub.publish(cmd)
        arrivals.append((time.perf_counter(), messages.stamp_seconds(msg)))
        if len(arrivals) == 1001:
            cpu["start"] = (cpu_seconds(comms.pid), time.process_time())

    sub = node.create_subscription(JointState, topics.JOINT_STATES, answer, qos)
    waiter, executor = ReadyWaiter(node, subscriptions=[sub]), SingleThreadedExecutor()
    executor.add_node(node)
    try:
        deadline = time.monotonic() + 120 + 10 * args.seconds
        while time.monotonic() < deadline:
            if args.executor:
                executor.spin_once(timeout_sec=0.1)
            else:
                waiter.wait(0.1)
                while (msg := take(sub)) is not None:
                    answer(msg)
            if len(arrivals) > 2000 and arrivals[-1][1] - arrivals[1000][1] >= args.seconds:
                cpu["end"] = (cpu_seconds(comms.pid), time.process_time())
                break
    finally:
        comms.terminate()
        comms.wait(10)
        waiter.destroy()
    data = np.array(arrivals[1000:])        # skip the start (the controller is being connected)
    if len(data) < 100:
        print("bench_lockstep: too few ticks measured", file=sys.stderr)
        return 1
    wall, sim = data[:, 0], data[:, 1]
    periods = np.diff(wall) * 1e3
    mode = "rclpy executor callback" if args.executor else "wait set"
    print(f"lockstep, 1 kHz physics + 1 kHz control, one external controller process ({mode}):")
    print(f"  ticks measured       {len(data)}")
    print(f"  real-time factor     {(sim[-1] - sim[0]) / (wall[-1] - wall[0]):.2f}")
    print(f"  tick period median   {np.median(periods):.3f} ms   p99 {np.percentile(periods, 99):.3f} ms")
    if "end" in cpu:
        per_tick = (np.array(cpu["end"]) - np.array(cpu["start"])) / (len(data) - 1) * 1e3
        print(f"  CPU per tick         comms manager {per_tick[0]:.3f} ms   controller {per_tick[1]:.3f} ms")
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())

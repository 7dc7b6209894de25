"""Benchmark: the comms manager in lockstep with one external controller process answering each tick.

    .venv/bin/python tools/bench_lockstep.py [--seconds 10]

The comms manager runs as its own process (1 kHz physics, 1 kHz control); this process answers
every /joint_states with a joint-PD effort command stamped with that tick (the same stand-prep PD
the comms manager uses in joint hold), so every physics step waits for a command that crossed DDS.
Prints the real-time factor and the median / p99 tick period (wall time between joint states).
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time

import numpy as np
import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from escher_core.sim.world import EscherWorld


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="sim seconds to measure")
    args = parser.parse_args()
    domain = 97
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    world = EscherWorld("standing")          # only for the PD gains and the stand-prep target
    kp, kd, target = world.hold_kp, world.hold_kd, world.hold_target
    names = list(world.joint_names)
    world.close()
    comms = subprocess.Popen([sys.executable] + os.environ.get("BENCH_COMMS_PREFIX", "").split() + ["-m", "escher_comms.comms_manager", "--ros-args", "-p",
                              "scenario:=standing"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.environ.update(ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    rclpy.init()
    node = rclpy.create_node("bench_controller")
    qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
    pub = node.create_publisher(JointState, "/comms_manager/effort_commands", qos)
    arrivals: list[tuple[float, float]] = []   # (wall, sim)

    def answer(msg: JointState) -> None:
        q, qd = np.asarray(msg.position), np.asarray(msg.velocity)
        cmd = JointState(name=names, effort=(kp * (target - q) - kd * qd).tolist())
        cmd.header.stamp = msg.header.stamp
        pub.publish(cmd)
        arrivals.append((time.perf_counter(), msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9))

    node.create_subscription(JointState, "/joint_states", answer, qos)
    try:
        deadline = time.monotonic() + 120 + 10 * args.seconds
        while time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.1)
            if len(arrivals) > 2000 and arrivals[-1][1] - arrivals[1000][1] >= args.seconds:
                break
    finally:
        comms.terminate()
        comms.wait(10)
    data = np.array(arrivals[1000:])        # skip the start (the controller is being connected)
    if len(data) < 100:
        print("bench_lockstep: too few ticks measured", file=sys.stderr)
        return 1
    wall, sim = data[:, 0], data[:, 1]
    periods = np.diff(wall) * 1e3
    print(f"lockstep, 1 kHz physics + 1 kHz control, one external controller process:")
    print(f"  ticks measured       {len(data)}")
    print(f"  real-time factor     {(sim[-1] - sim[0]) / (wall[-1] - wall[0]):.2f}")
    print(f"  tick period median   {np.median(periods):.3f} ms   p99 {np.percentile(periods, 99):.3f} ms")
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())

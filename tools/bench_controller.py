#!/usr/bin/env python3
"""Time one momentum controller tick (model update + QP build + solve) for two feet + one hand.

    .venv/bin/python tools/bench_controller.py [--ticks 3000] [--profile] [--lockstep 5]

The robot stands in scenario_box with the right palm on the box top (HAND_ON_BOX), the hand
contact fully loaded and a 15 N normal-force setpoint; the loop is closed (PyBullet 1 kHz), so
every tick is a warm-started solve of a slightly different QP, as in operation.  Only the
controller's step() is timed (wall clock, perf_counter).  Prints median, p90, p99 and max, the
split into model update / QP build / OSQP solve, and the real-time factor of the pure-Python
loop (controller + physics).  With --lockstep S it also starts the comms_manager, the
state_estimator (the base estimate the controller needs) and the momentum_controller nodes as separate processes (DDS domain 42, localhost) and reports the
real-time factor of the lockstep loop over S s of sim time after the controller took over.
"""
from __future__ import annotations

import argparse
import time

import numpy as np

from escher_comms.hardware import EscherWorld
from escher_core import messages, topics
from escher_core.control import MomentumController
from escher_core.control.sim_loop import ClosedLoop
from escher_core.model.postures import HAND_ON_BOX


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=3000, help="timed control ticks (default 3000)")
    ap.add_argument("--profile", action="store_true", help="cProfile the timed ticks")
    ap.add_argument("--lockstep", type=float, default=0.0, metavar="S",
                    help="also measure the DDS lockstep loop's real-time factor over S s of sim time")
    args = ap.parse_args()
    bench_tick(args)
    if args.lockstep > 0:
        bench_lockstep(args.lockstep)


def bench_lockstep(sim_seconds: float, domain: int = 42) -> None:
    import os
    import subprocess
    import sys

    import rclpy
    from escher_interfaces.msg import ControllerStatus
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    procs = [subprocess.Popen([sys.executable, "-m", mod, "--ros-args", *sum((["-p", p] for p in params), [])],
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
             for mod, params in (("escher_comms.comms_manager", ["scenario:=standing", "use_sim_time:=true"]),
                                 ("escher_state.state_estimator", []),
                                 ("escher_control.momentum_controller", ["settle_time:=0.5", "use_sim_time:=true"]))]
    ctx = Context()
    rclpy.init(context=ctx, domain_id=domain)
    try:
        node = rclpy.create_node("bench_probe", context=ctx)
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        stamps: list[tuple[float, float]] = []
        fallbacks = [0]

        def on_status(msg):
            stamps.append((messages.stamp_seconds(msg), time.monotonic()))
            fallbacks[0] += int(msg.fallback)
        node.create_subscription(ControllerStatus, topics.CONTROLLER_STATUS, on_status,
                                 QoSProfile(depth=100000, reliability=ReliabilityPolicy.RELIABLE))
        deadline = time.monotonic() + 120 + 20 * sim_seconds
        while time.monotonic() < deadline and (not stamps or stamps[-1][0] - stamps[0][0] < sim_seconds + 0.5):
            ex.spin_once(timeout_sec=0.05)
        if len(stamps) < 2:
            print("lockstep: no controller status received")
            return
        t0 = next(i for i, s in enumerate(stamps) if s[0] >= stamps[0][0] + 0.5)  # skip the takeover
        sim = stamps[-1][0] - stamps[t0][0]
        wall = stamps[-1][1] - stamps[t0][1]
        print(f"lockstep loop (comms_manager + state_estimator + momentum_controller over DDS, 1 kHz physics and control): "
              f"{sim:.2f} s sim in {wall:.2f} s wall, real-time factor {sim / wall:.3f}, "
              f"{len(stamps) - t0} ticks, fallbacks {fallbacks[0]}")
    finally:
        rclpy.shutdown(context=ctx)
        for p in procs:
            p.terminate()
        for p in procs:
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()


def bench_tick(args) -> None:

    world = EscherWorld("box", physics_rate=1000.0)
    world.reset("hand_on_box")
    ctrl = MomentumController()
    ctrl.set_posture_reference("hand_on_box")
    loop = ClosedLoop(world, ctrl, hold_target=HAND_ON_BOX)
    loop.hold(0.3)
    loop.handover()
    loop.run(0.5, before_tick=lambda k: ctrl.set_contact_weights({"right_hand": min(1.0, (k + 1) / 400)}))
    ctrl.set_hand_wrench("right_hand", [0.0, 0.0, 15.0])
    loop.run(0.2)

    # instrument the three phases of a tick
    model, phases = ctrl.model, {"update": [], "solve": []}
    orig_update = model.update

    def timed_update(q, v):
        t = time.perf_counter()
        orig_update(q, v)
        phases["update"].append(time.perf_counter() - t)
    model.update = timed_update

    ticks, iters = [], []
    prof = None
    if args.profile:
        import cProfile
        prof = cProfile.Profile()
    wall0 = time.perf_counter()
    for _ in range(args.ticks):
        st = world.state()
        if prof:
            prof.enable()
        t = time.perf_counter()
        res = ctrl.step(st.q, st.v, st.time)
        ticks.append(time.perf_counter() - t)
        if prof:
            prof.disable()
        qp = ctrl._last_qp
        phases["solve"].append(qp.last_solve_time)
        iters.append(res.iterations)
        world.step(res.tau)
    wall = time.perf_counter() - wall0
    model.update = orig_update
    ms = np.array(ticks) * 1e3
    up, so = np.array(phases["update"]) * 1e3, np.array(phases["solve"]) * 1e3
    print(f"controller tick, two feet + right hand ({ctrl._last_qp.nx} QP variables, "
          f"{ctrl._last_qp.m} constraints), {args.ticks} closed-loop ticks:")
    print(f"  median {np.median(ms):.3f} ms   p90 {np.percentile(ms, 90):.3f} ms   "
          f"p99 {np.percentile(ms, 99):.3f} ms   max {ms.max():.3f} ms")
    print(f"  split (median): model update {np.median(up):.3f} ms, OSQP solve {np.median(so):.3f} ms, "
          f"tasks + build + output {np.median(ms - up - so):.3f} ms;  OSQP iterations median "
          f"{int(np.median(iters))}, max {max(iters)}")
    print(f"  fallbacks {loop.fallbacks}, real-time factor of controller + physics loop "
          f"{args.ticks * world.dt / wall:.2f}")
    if prof:
        import pstats
        pstats.Stats(prof).sort_stats("tottime").print_stats(18)


if __name__ == "__main__":
    main()

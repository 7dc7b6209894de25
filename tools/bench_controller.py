#!/usr/bin/env python3
"""Time one momentum controller tick (model update + QP build + solve) for two feet + one hand.

    .venv/bin/python tools/bench_controller.py [--ticks 3000] [--profile | --pyinstrument] [--lockstep 5] [--json]
    .venv/bin/python tools/bench_controller.py --compare-tsid [--blocks 10] [--block-ticks 300] [--json]

The robot stands in scenario_box with the right palm on the box top (tools/bench_scene.py), the
hand contact fully loaded and a 15 N normal-force setpoint; the loop is closed (PyBullet 1 kHz), so
every tick is a warm-started solve of a slightly different QP, as in operation.  Only the
controller's step() is timed (wall clock, perf_counter).  Prints median, p90, p99 and max, the
split into model update / task terms / QP build / OSQP update (data + KKT refactorisation) / OSQP
solve / the rest (status, torques), and the real-time factor of the pure-Python loop (controller +
physics).  --profile (cProfile) or --pyinstrument profiles the timed ticks.  With --lockstep S it
also starts the comms_manager, the state_estimator (the base estimate the controller needs) and
the momentum_controller nodes as separate processes (DDS domain
42, localhost) and reports the real-time factor of the lockstep loop over S s of sim time after
the controller took over.

--compare-tsid times TSID's tick on the equivalent problem over the same states, alternating
blocks in one run (tools/tsid_compare.py states the problem and where the two formulations
differ; TSID runs in its own environment build/tsid-venv, built by tools/tsid_venv.sh on first use).
--json prints one JSON object (with --compare-tsid: escher_median_ms, tsid_median_ms, ratio, ...).
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_scene import hand_on_box_loop  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=3000, help="timed control ticks (default 3000)")
    ap.add_argument("--profile", action="store_true", help="cProfile the timed ticks")
    ap.add_argument("--pyinstrument", action="store_true", help="pyinstrument (sampling) profile of the timed ticks")
    ap.add_argument("--lockstep", type=float, default=0.0, metavar="S",
                    help="also measure the DDS lockstep loop's real-time factor over S s of sim time")
    ap.add_argument("--compare-tsid", action="store_true", help="escher's tick against TSID's (tools/tsid_compare.py)")
    ap.add_argument("--blocks", type=int, default=10, help="--compare-tsid: alternating blocks (default 10)")
    ap.add_argument("--block-ticks", type=int, default=300, help="--compare-tsid: ticks per block (default 300)")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    args = ap.parse_args()
    if min(args.ticks, args.blocks, args.block_ticks) < 1:
        ap.error("--ticks, --blocks and --block-ticks must be >= 1")
    if args.compare_tsid:
        from tsid_compare import compare, print_report
        r = compare(hand_on_box_loop(), args.blocks, args.block_ticks)
        if args.json:
            print(json.dumps(r, indent=1))
        else:
            print_report(r)
        return
    r = bench_tick(args)
    if args.json:
        print(json.dumps(r, indent=1))
    if args.lockstep > 0:
        bench_lockstep(args.lockstep)


def bench_lockstep(sim_seconds: float, domain: int = 42) -> None:
    import os
    import subprocess
    import sys

    import rclpy
    from escher_interfaces.msg import ControllerStatus

    from escher_core import topics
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
            stamps.append((msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9, time.monotonic()))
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


class TickSplit:
    """Wall time of each part of controller.step(), by wrapping the parts on the instances."""

    PARTS = ("update", "tasks", "build", "solve", "solver")

    def __init__(self, ctrl):
        self.t = {p: 0.0 for p in self.PARTS}
        self.per_tick = {p: [] for p in self.PARTS}
        self.restore = []
        self.wrap(ctrl.model, "update", "update")
        for task in ctrl.tasks.values():
            self.wrap(task, "term", "tasks")
        self.qp = qp = ctrl.qp
        self.wrap(qp, "build", "build")
        self.wrap(qp, "solve", "solve")

    def wrap(self, obj, name: str, part: str) -> None:
        fn = getattr(obj, name)

        def timed(*a, **kw):
            t0 = time.perf_counter()
            try:
                return fn(*a, **kw)
            finally:
                self.t[part] += time.perf_counter() - t0
        setattr(obj, name, timed)
        self.restore.append((obj, name))

    def tick_done(self) -> None:
        self.t["solver"] = self.qp.last_solve_time
        self.t["solve"] -= self.qp.last_solve_time
        for p in self.PARTS:
            self.per_tick[p].append(self.t[p])
            self.t[p] = 0.0

    def close(self) -> None:
        for obj, name in self.restore:
            delattr(obj, name)


def bench_tick(args) -> dict:
    loop = hand_on_box_loop()
    world, ctrl = loop.world, loop.ctrl
    split = TickSplit(ctrl)
    ticks, cpu, iters = [], [], []
    prof = None
    if args.profile:
        import cProfile
        prof = cProfile.Profile()
    elif args.pyinstrument:
        import pyinstrument
        prof = pyinstrument.Profiler(interval=0.0005)
    wall0 = time.perf_counter()
    for _ in range(args.ticks):
        st = world.state()
        if args.profile:
            prof.enable()
        elif prof:
            prof.start()
        t, c = time.perf_counter(), time.thread_time()
        res = ctrl.step(st.q, st.v, st.time)
        ticks.append(time.perf_counter() - t)
        cpu.append(time.thread_time() - c)
        if args.profile:
            prof.disable()
        elif prof:
            prof.stop()
        split.tick_done()
        iters.append(res.iterations)
        world.step(res.tau)
    wall = time.perf_counter() - wall0
    split.close()
    ms = np.array(ticks) * 1e3
    parts = {p: np.array(v) * 1e3 for p, v in split.per_tick.items()}
    rest = ms - sum(parts.values())
    qp = ctrl.qp
    r = {"ticks": args.ticks, "variables": qp.nz, "rows": qp.m,
         "median_ms": float(np.median(ms)), "cpu_median_ms": float(np.median(cpu) * 1e3),
         "p90_ms": float(np.percentile(ms, 90)),
         "p99_ms": float(np.percentile(ms, 99)), "max_ms": float(ms.max()),
         "split_median_ms": {**{p: float(np.median(v)) for p, v in parts.items()}, "rest": float(np.median(rest))},
         "solver_iterations_median": int(np.median(iters)), "solver_iterations_max": int(max(iters)),
         "fallbacks": loop.fallbacks, "loop_real_time_factor": args.ticks * world.dt / wall}
    if not args.json:
        sm = r["split_median_ms"]
        print(f"controller tick, two feet + right hand ({qp.nz} QP variables, {qp.m} constraint rows), "
              f"{args.ticks} closed-loop ticks:")
        print(f"  median {r['median_ms']:.3f} ms (CPU {r['cpu_median_ms']:.3f} ms)   p90 {r['p90_ms']:.3f} ms   p99 {r['p99_ms']:.3f} ms   "
              f"max {r['max_ms']:.3f} ms")
        print(f"  split (medians, ms): model update {sm['update']:.3f}, task terms {sm['tasks']:.3f}, "
              f"QP build {sm['build']:.3f}, solver {sm['solver']:.3f} (+ {sm['solve']:.3f} around it), "
              f"rest {sm['rest']:.3f};  solver iterations median {r['solver_iterations_median']}, "
              f"max {r['solver_iterations_max']}")
        print(f"  fallbacks {loop.fallbacks}, real-time factor of controller + physics loop "
              f"{r['loop_real_time_factor']:.2f}")
    if args.profile:
        import pstats
        pstats.Stats(prof, stream=sys.stderr if args.json else sys.stdout).sort_stats("tottime").print_stats(25)
    elif prof:
        print(prof.output_text(unicode=False, color=False, show_all=False), file=sys.stderr if args.json else sys.stdout)
    return r


if __name__ == "__main__":
    main()

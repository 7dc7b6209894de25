"""Benchmark: the real-time factor of the whole graph (comms manager, momentum controller, motion
manager, friction estimator as separate processes over DDS, lockstep, 1 kHz physics and control,
box scenario) with the controller in charge.

    netns-run .venv/bin/python tools/bench_graph.py [--scene stand|multi_contact|hold] [--seconds 20]
        [--windows 3] [--warmup 2] [--domain 91] [--json] [--profile DIR] [--pyspy DIR]

--scene: `stand` (default: Stand Prep -> Stand, two feet), `multi_contact` (then Stand Manipulate,
the right palm to the box top and loaded to 15 N, as in `escher demo`), or `hold` (no behavior
requested: the robot stays in the comms manager's joint hold and nothing waits for the controller;
not the lockstep loop). After the scene is reached and --warmup s of sim time, it measures windows
of --seconds of wall time: the sim time the comms manager advanced (from /clock, taken on a
wait-set thread so the probe itself costs little), the share of ticks the controller answered
(its status messages, counted without deserialising), and each node's CPU time per sim tick (1 kHz)
and resident memory. Prints, per window and as medians, the real-time factor and per node CPU
ms per tick and RSS; --json prints one object instead (real_time_factor, and per node
cpu_ms_per_tick, rss_mb).

--profile DIR runs every node under tools/node_timer.py (CPU timers around the functions of its
tick; about 1 us per wrapped call, so the real-time factor of such a run is a little lower) and
prints each node's CPU per tick split by function (exclusive times; "Fast DDS threads" and
"unwrapped Python" for the rest); DIR/<node>.json holds the totals. --pyspy DIR adds one window
in which py-spy samples every node instead (tools/node_profile.py; raw stacks in DIR/<node>.txt).
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import threading
import time
from pathlib import Path

import rclpy
from escher_interfaces.msg import ControllerStatus, MotionState
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

sys.path.insert(0, str(Path(__file__).resolve().parent))
from node_profile import parts_of, rss_mb, start_pyspy, thread_cpu, top_functions  # noqa: E402
from node_timer import __file__ as NODE_TIMER  # noqa: E402

from escher_bringup.commands.launch import graph_nodes  # noqa: E402
from escher_bringup.graph import NODES, Graph  # noqa: E402
from escher_ros.intake import IntakeThread, TakenByCaller  # noqa: E402

from escher_core import messages, topics  # noqa: E402

SCENES = ("stand", "multi_contact", "hold")


class TimedGraph(Graph):
    """The graph with every node started under tools/node_timer.py (totals in `profile_dir`)."""

    def __init__(self, *args, profile_dir: Path, **kwargs):
        super().__init__(*args, **kwargs)
        self.profile_dir = profile_dir

    def command(self, spec):
        cmd = super().command(spec)
        i = cmd.index("-m")
        return [cmd[0], NODE_TIMER, str(self.profile_dir / f"{spec.name}.json"), NODES[spec.name], *cmd[i + 2:]]


def timer_totals(profile_dir: Path, name: str) -> dict:
    try:
        return json.loads((profile_dir / f"{name}.json").read_text())
    except (FileNotFoundError, json.JSONDecodeError):
        return {"functions": {}, "threads": {"dds": 0.0, "python": 0.0}}


def function_split(before: dict, after: dict, ticks: float, top: int = 14) -> dict:
    """ms per tick of each wrapped function (exclusive), the Fast DDS threads and the rest."""
    out = {}
    for k, v in after["functions"].items():
        b = before["functions"].get(k, [0, 0.0, 0.0])
        out[k] = (v[2] - b[2]) / ticks * 1e3
    py = (after["threads"]["python"] - before["threads"]["python"]) / ticks * 1e3
    dds = (after["threads"]["dds"] - before["threads"]["dds"]) / ticks * 1e3
    ranked = dict(sorted(((k, ms) for k, ms in out.items() if ms > 0.0005), key=lambda kv: -kv[1])[:top])
    return {"Fast DDS threads": dds, **ranked, "unwrapped Python": py - sum(out.values())}


class Probe:
    """The newest /clock (s), the count of controller status messages and the newest motion
    state, taken on one wait-set thread (status messages raw: counted, never deserialised)."""

    def __init__(self, node: Node) -> None:
        self.t, self.statuses, self.behavior = 0.0, 0, ""
        self.lock = threading.Lock()
        direct = TakenByCaller()
        reliable = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        subs = [node.create_subscription(Clock, topics.CLOCK, lambda _m: None, reliable, callback_group=direct),
                node.create_subscription(ControllerStatus, topics.CONTROLLER_STATUS, lambda _m: None,
                                         reliable, callback_group=direct),
                node.create_subscription(MotionState, topics.MOTION_STATE, lambda _m: None, latched,
                                         callback_group=direct)]
        self.intake = IntakeThread(node, subs, self.on_message, name="probe intake",
                                   raw=lambda topic: topic.endswith("status"))
        self.intake.start()

    def on_message(self, topic: str, msg) -> None:
        with self.lock:
            if topic == topics.CLOCK:
                self.t = messages.time_seconds(msg.clock)
            elif topic.endswith("status"):
                self.statuses += 1
            else:
                self.behavior = msg.behavior

    def now(self) -> tuple[float, int]:
        with self.lock:
            return self.t, self.statuses


def reach_scene(scene: str) -> None:
    """Drive the motion manager to the scene through its services (as `escher demo` does)."""
    if scene == "hold":
        return
    from escher_bringup.client import GraphClient, GraphError
    with GraphClient("bench_graph_client") as client:
        if not client.spin_until(lambda: client.motion_state is not None, 120):
            raise GraphError("no /motion_manager/state within 120 s")
        if scene == "multi_contact":
            client.load_hand_on_box(15.0)
        else:
            client.request_behavior("stand")
            client.wait_sim(1.5)


def window(probe: Probe, pids: dict, seconds: float, profile_dir: Path | None = None,
           timer_dir: Path | None = None) -> dict:
    t0, s0 = probe.now()
    wall0 = time.monotonic()
    c0 = {n: thread_cpu(p) for n, p in pids.items()}
    f0 = {n: timer_totals(timer_dir, n) for n in pids} if timer_dir else {}
    spies = {n: start_pyspy(p, seconds, profile_dir / f"{n}.txt") for n, p in pids.items()} if profile_dir else {}
    time.sleep(seconds)
    t1, s1 = probe.now()
    wall1 = time.monotonic()
    c1 = {n: thread_cpu(p) for n, p in pids.items()}
    f1 = {n: timer_totals(timer_dir, n) for n in pids} if timer_dir else {}
    ticks = max(1.0, (t1 - t0) * 1000.0)
    out = {"real_time_factor": (t1 - t0) / (wall1 - wall0), "sim_s": t1 - t0, "wall_s": wall1 - wall0,
           "controlled_fraction": (s1 - s0) / ticks, "nodes": {}}
    for n, p in pids.items():
        dds = (c1[n]["dds"] - c0[n]["dds"]) / ticks * 1e3
        py = (c1[n]["python"] - c0[n]["python"]) / ticks * 1e3
        out["nodes"][n] = {"cpu_ms_per_tick": dds + py, "dds_cpu_ms_per_tick": dds, "rss_mb": rss_mb(p)}
        if n in f1:
            out["nodes"][n]["functions_ms_per_tick"] = function_split(f0[n], f1[n], ticks)
        if n in spies:
            spies[n].wait(seconds + 30)
            raw = profile_dir / f"{n}.txt"
            if raw.is_file():
                parts = {k: share * py for k, share in parts_of(raw, n).items()}
                out["nodes"][n]["parts_ms_per_tick"] = {"DDS threads": dds, **parts}
                out["nodes"][n]["top_functions"] = top_functions(raw)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", choices=SCENES, default="stand", help="what the robot does (default stand)")
    ap.add_argument("--seconds", type=float, default=20.0, help="wall time per window (default 20)")
    ap.add_argument("--windows", type=int, default=3, help="measurement windows (default 3)")
    ap.add_argument("--warmup", type=float, default=2.0, help="sim time after the scene before measuring (default 2 s)")
    ap.add_argument("--domain", type=int, default=91, help="ROS_DOMAIN_ID of the benchmark graph")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--profile", metavar="DIR", help="run the nodes under tools/node_timer.py: CPU per tick by function")
    ap.add_argument("--pyspy", metavar="DIR", help="one more window with py-spy on every node (raw stacks in DIR)")
    args = ap.parse_args()
    if args.seconds <= 0 or args.windows < 1 or args.warmup < 0:
        ap.error("--seconds must be > 0, --windows >= 1, --warmup >= 0")
    env = dict(os.environ, ROS_DOMAIN_ID=str(args.domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    env.pop("ROS_LOCALHOST_ONLY", None)
    os.environ.update(ROS_DOMAIN_ID=str(args.domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    os.environ.pop("ROS_LOCALHOST_ONLY", None)
    say = (lambda s: print(s, file=sys.stderr, flush=True)) if args.json else (lambda s: print(s, flush=True))
    rclpy.init()
    node = Node("bench_graph")
    probe = Probe(node)
    result = {"scene": args.scene, "windows": []}
    timer_dir = Path(args.profile).resolve() if args.profile else None
    if timer_dir:
        timer_dir.mkdir(parents=True, exist_ok=True)
        for old in timer_dir.glob("*.json"):
            old.unlink()
    graph = (TimedGraph(graph_nodes("box"), env=env, profile_dir=timer_dir) if timer_dir
             else Graph(graph_nodes("box"), env=env))
    with graph:
        reach_scene(args.scene)
        start = probe.now()[0]
        deadline = time.monotonic() + 180.0
        while probe.now()[0] < start + args.warmup:
            if graph.dead() or time.monotonic() > deadline:
                print(f"the graph did not run {args.warmup} s of sim time: {graph.dead() or 'too slow'}",
                      file=sys.stderr)
                return 1
            time.sleep(0.2)
        pids = {name: proc.pid for name, proc in graph.procs.items()}
        for w in range(args.windows):
            r = window(probe, pids, args.seconds, timer_dir=timer_dir)
            result["windows"].append(r)
            say(f"window {w + 1}: real-time factor {r['real_time_factor']:.3f} ({r['sim_s']:.2f} s sim in "
                f"{r['wall_s']:.1f} s), controller answered {100 * r['controlled_fraction']:.0f} % of ticks; "
                "CPU ms/tick (RSS MB): " + ", ".join(f"{n} {v['cpu_ms_per_tick']:.2f} ({v['rss_mb']:.0f})"
                                                     for n, v in r["nodes"].items()))
        if args.pyspy:
            d = Path(args.pyspy)
            d.mkdir(parents=True, exist_ok=True)
            result["pyspy"] = window(probe, pids, args.seconds, d)
        dead = graph.dead()
    result["behavior_at_end"] = probe.behavior
    probe.intake.stop()
    node.destroy_node()
    rclpy.shutdown()
    if dead:
        print(f"nodes exited during the benchmark: {dead}", file=sys.stderr)
        return 1
    ws = result["windows"]
    result["real_time_factor"] = statistics.median(w["real_time_factor"] for w in ws)
    result["controlled_fraction"] = statistics.median(w["controlled_fraction"] for w in ws)
    result["nodes"] = {n: {k: statistics.median(w["nodes"][n][k] for w in ws)
                           for k in ("cpu_ms_per_tick", "dds_cpu_ms_per_tick", "rss_mb")} for n in pids}
    if timer_dir:
        for n in pids:
            result["nodes"][n]["functions_ms_per_tick"] = {
                k: statistics.median(w["nodes"][n]["functions_ms_per_tick"].get(k, 0.0) for w in ws)
                for k in ws[-1]["nodes"][n]["functions_ms_per_tick"]}
    if args.json:
        print(json.dumps(result, indent=1))
        return 0
    print(f"median real-time factor {result['real_time_factor']:.3f} over {args.windows} windows of "
          f"{args.seconds:.0f} s (scene {args.scene}, behavior at the end: {probe.behavior})")
    print("median CPU ms per sim tick (of which Fast DDS threads), RSS MB: " + ", ".join(
        f"{n} {v['cpu_ms_per_tick']:.2f} ({v['dds_cpu_ms_per_tick']:.2f}), {v['rss_mb']:.0f} MB"
        for n, v in result["nodes"].items()))
    if timer_dir:
        for n in pids:
            print(f"{n} CPU ms per tick by function (exclusive, median): "
                  + ", ".join(f"{k} {ms:.3f}" for k, ms in result["nodes"][n]["functions_ms_per_tick"].items()))
    for n, v in result.get("pyspy", {}).get("nodes", {}).items():
        parts = v.get("parts_ms_per_tick", {})
        print(f"py-spy {n} ({v['cpu_ms_per_tick']:.2f} ms/tick): " + ", ".join(f"{k} {ms:.3f}" for k, ms in parts.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Where a node process spends its CPU: per-thread CPU from /proc and py-spy samples of its Python
threads, sorted into named parts (tools/bench_graph.py --profile).

py-spy (the `bench` extra) samples a running process from outside, without pausing it
(--nonblocking) and without touching its code; it sees only Python threads, and with --gil only
the thread holding the GIL (its idle detection alone counted threads blocked in rcl_wait as
busy: 17-46 % of the samples). The Python threads' CPU (from /proc) is split by those shares. The Fast DDS threads (named dds.*) run no Python: their CPU is read from
/proc/PID/task/*/stat and reported as one part, "DDS threads". A sample is given to the part of
the leaf-most frame that matches one of the node's patterns (`PARTS`); the rest is "other".
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
from collections import Counter
from pathlib import Path

_TICK = os.sysconf("SC_CLK_TCK")

# node -> [(part, [patterns "function (file-suffix"])]; the leaf-most matching frame decides
PARTS: dict[str, list[tuple[str, list[str]]]] = {
    "comms_manager": [
        ("physics step", ["step (escher_core/sim/world.py", "joint_hold_efforts (", "_apply_wrenches ("]),
        ("sensor reads", ["state (escher_core/sim/world.py", "ankle_wrench (", "imu (escher_core/sim",
                          "ground_truth (", "_update_imu ("]),
        ("publishing (rclpy publish)", ["publish (rclpy/publisher.py", "get_subscription_count ("]),
        ("message filling", ["publish_sensors (", "publish_ground_truth (", "fill_vector (", "fill_quaternion (",
                             "float_array (", "to_time ("]),
        ("command wait + take", ["wait_for_command (", "poll_commands (", "take (escher_ros", "on_command (",
                                 "validate_command (", "wait (escher_ros"]),
        ("executor spin (services)", ["spin_once ("]),
        ("loop", ["run (escher_comms"]),
    ],
    "momentum_controller": [
        ("model update (Pinocchio)", ["update (escher_core/model/robot_model.py", "check_state ("]),
        ("task terms", ["term (escher_core/control/tasks"]),
        ("QP build", ["build (escher_core/control/qp.py", "world_wrench_map ("]),
        ("OSQP update + solve", ["solve (escher_core/control/qp.py", "solve (osqp", "update (osqp"]),
        ("controller step (rest)", ["step (escher_core/control/controller.py", "_fill_state (", "_local_map ("]),
        ("state from messages", ["_state (escher_control", "catch_up_odom ("]),
        ("command + status publish", ["publish (rclpy/publisher.py", "publish_status ("]),
        ("message take (deserialise)", ["take (escher_ros"]),
        ("node tick (rest)", ["on_joint_states (", "on_fast_message ("]),
        ("executor", ["spin_once (", "spin (rclpy"]),
    ],
    "motion_manager": [
        ("kinematics (Pinocchio)", ["escher_core/motion/kinematics.py"]),
        ("machines + support checks", ["escher_core/motion/"]),
        ("publishing", ["publish (rclpy/publisher.py"]),
        ("message take / deserialise", ["take (escher_ros", "deserialize"]),
        ("node tick (rest)", ["on_sensor (escher_motion", "on_joint_states (escher_motion", "on_odom ("]),
        ("executor", ["spin_once (", "spin (rclpy"]),
    ],
    "friction_estimator": [
        ("observer + Algorithm 1", ["escher_core/friction/", "escher_core/estimation/"]),
        ("kinematics (Pinocchio)", ["escher_core/model/robot_model.py"]),
        ("message conversion", ["escher_core/messages.py"]),
        ("message take (deserialise)", ["take (escher_ros"]),
        ("node tick (rest)", ["on_sensor (escher_friction", "on_message (escher_friction"]),
        ("publishing", ["publish (rclpy/publisher.py"]),
        ("executor", ["spin_once (", "spin (rclpy"]),
    ],
}


def thread_cpu(pid: int) -> dict[str, float]:
    """CPU seconds so far of a process's threads, grouped: 'dds' (Fast DDS threads) and 'python'."""
    out = {"dds": 0.0, "python": 0.0}
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            stat = open(f"/proc/{pid}/task/{tid}/stat").read()
        except FileNotFoundError:
            continue
        comm = stat[stat.index("(") + 1:stat.rindex(")")]
        fields = stat.rsplit(")", 1)[1].split()
        out["dds" if comm.startswith("dds.") else "python"] += (int(fields[11]) + int(fields[12])) / _TICK
    return out


def rss_mb(pid: int) -> float:
    """Resident memory (MB) of a process (VmRSS)."""
    for line in open(f"/proc/{pid}/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    return float("nan")


def start_pyspy(pid: int, seconds: float, out: Path, rate: int = 200) -> subprocess.Popen:
    """py-spy record of `pid` for `seconds`, collapsed stacks to `out` (raw format)."""
    exe = Path(sys.executable).with_name("py-spy")
    return subprocess.Popen([str(exe), "record", "--pid", str(pid), "--duration", str(int(round(seconds))),
                             "--rate", str(rate), "--format", "raw", "--nonblocking", "--gil", "-o", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


_LINE = re.compile(r":\d+\)")


def parts_of(raw: Path, node: str) -> dict[str, float]:
    """Share (0-1) of the node's Python samples per part (PARTS), from py-spy's raw output."""
    counts: Counter = Counter()
    patterns = PARTS.get(node, [])
    for line in raw.read_text().splitlines():
        stack, _, n = line.rpartition(" ")
        if not n.isdigit():
            continue
        frames = [_LINE.sub(")", f) for f in stack.split(";")]
        part = "other"
        for frame in reversed(frames):
            hit = next((name for name, pats in patterns if any(p in frame for p in pats)), None)
            if hit:
                part = hit
                break
        counts[part] += int(n)
    total = sum(counts.values()) or 1
    return {k: v / total for k, v in counts.most_common()}


def top_functions(raw: Path, n: int = 12) -> list[tuple[str, float]]:
    """The n functions with the largest inclusive share of the samples."""
    incl: Counter = Counter()
    total = 0
    for line in raw.read_text().splitlines():
        stack, _, c = line.rpartition(" ")
        if not c.isdigit():
            continue
        total += int(c)
        for f in set(_LINE.sub(")", f) for f in stack.split(";")):
            incl[f] += int(c)
    return [(f, c / max(total, 1)) for f, c in incl.most_common(n)]

"""Processes that write bags and are killed with SIGKILL or measure themselves, for the durable-bag
tests (tests/core/bag/test_durable.py, tests/bringup/test_bag_truncated.py; no tests here):

    python -m tests.core.bag.killed_writers write BAG N           # N JointStates; peak-RSS growths
    python -m tests.core.bag.killed_writers write-forever BAG     # flushes every 500, says so
    python -m tests.core.bag.killed_writers copy SRC DST SECONDS  # SRC's messages, then SIGKILL

`write` prints one JSON line; `write-forever` one line per flush (the messages written so far)
until it is killed; `copy` writes SRC's messages up to SECONDS of log time after its first (0: all),
flushes and kills itself with SIGKILL, as a recorder killed SECONDS into a run.
"""
from __future__ import annotations

import json
import os
import signal
import sys
from pathlib import Path

from rclpy.serialization import serialize_message

from escher_core.bag import BagReader, BagWriter, make_qos
from tests.core.bag.samples import JOINT_STATES, joint_state

JOINT_STATE = "sensor_msgs/msg/JointState"


def joint_state_cdr(i: int) -> bytes:
    """A 38-joint JointState (about 1.5 kB) whose position[0] is i."""
    msg = joint_state(0, 1_000_000 * (i + 1))
    msg.position[0] = float(i)
    return serialize_message(msg)


def vm_kb(field: str) -> int:
    """VmRSS, VmHWM, ... of this process, kB."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1])
    raise KeyError(field)


def write_big(path: Path, n: int) -> None:
    """Writes n JointStates, closes, reads them back; prints the peak-RSS growths (MB) as JSON."""
    data = joint_state_cdr(0)
    with BagWriter(path) as w:
        w.add_topic(JOINT_STATES, JOINT_STATE, [make_qos()])
        for i in range(n):
            if i == 5000:
                base = vm_kb("VmRSS")
            w.write_cdr(JOINT_STATES, 1_000_000 * (i + 1), data)
    write_growth = (vm_kb("VmHWM") - base) / 1024
    Path("/proc/self/clear_refs").write_text("5")   # VmHWM := VmRSS (Linux)
    base = vm_kb("VmRSS")
    with BagReader(path) as r:   # the integrity pass at open reads the file as a stream
        count = sum(1 for _ in r.messages(raw=True))
    print(json.dumps({"bytes": (path / f"{path.name}.mcap").stat().st_size,
                      "write_growth_mb": write_growth,
                      "read_growth_mb": (vm_kb("VmHWM") - base) / 1024, "read_messages": count}))


def write_forever(path: Path) -> None:
    with BagWriter(path, flush_period=3600.0) as w:
        w.add_topic(JOINT_STATES, JOINT_STATE)
        i = 0
        while True:
            w.write_cdr(JOINT_STATES, 1_000_000 * (i + 1), joint_state_cdr(i))
            i += 1
            if i % 500 == 0:
                w.flush()
                print(i, flush=True)


def copy_then_die(src: Path, dst: Path, until_s: float) -> None:
    with BagReader(src) as r:
        info = r.info()
        w = BagWriter(dst)   # today's definitions: the reader gives older wires as today's
        for topic in info.topics.values():
            w.add_topic(topic.name, topic.msgtype, topic.offered_qos)
        for topic, t, data in r.messages(raw=True):
            if until_s and t > info.start_ns + until_s * 1e9:
                break
            w.write_cdr(topic, t, data)
        w.flush()
    os.kill(os.getpid(), signal.SIGKILL)


if __name__ == "__main__":
    role = sys.argv[1]
    if role == "write":
        write_big(Path(sys.argv[2]), int(sys.argv[3]))
    elif role == "write-forever":
        write_forever(Path(sys.argv[2]))
    elif role == "copy":
        copy_then_die(Path(sys.argv[2]), Path(sys.argv[3]), float(sys.argv[4]))
    else:
        sys.exit(f"unknown role {role!r}; accepted: write, write-forever, copy")

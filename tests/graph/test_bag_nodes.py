"""bag_recorder and bag_player as separate processes over real DDS (domains: tests.graph.support).

The recorder must lose nothing: a 1 kHz sensor_msgs/JointState publisher (reliable, keep-last 10,
the sensor QoS of the graph) runs for ESCHER_BAG_RECORD_SECONDS (default 3 s; the issue's
acceptance run is 30 s) and every published message is in the bag, in order. A recorder stopped
by SIGINT or SIGTERM leaves a complete bag (footer, index, CRCs). The player replays a bag into a
subscriber with the same count, /clock from the bag's log times, and latched topics latched.

The publisher and the listener are tests/graph/bag_peers.py, run as their own processes.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from escher_core import messages, topics
from tests.graph.support import ROOT, domain, ros_env

pytestmark = pytest.mark.dds

VENV_BIN = Path(sys.executable).parent
RECORD_SECONDS = float(os.environ.get("ESCHER_BAG_RECORD_SECONDS", "3"))
RATE = 1000.0
JOINT_STATES, MOTION_STATE = topics.absolute(topics.JOINT_STATES), topics.absolute(topics.MOTION_STATE)


def start(cmd: list[str], domain_id: int, log: Path) -> subprocess.Popen:
    return subprocess.Popen(cmd, env=ros_env(domain_id), stdout=open(log, "w"), cwd=ROOT,
                            stderr=subprocess.STDOUT, start_new_session=True)


def stop(proc: subprocess.Popen, sig=signal.SIGINT, timeout: float = 30.0) -> int:
    if proc.poll() is None:
        proc.send_signal(sig)
    try:
        return proc.wait(timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        raise


def wait_for_line(log: Path, text: str, proc: subprocess.Popen, timeout: float = 30.0) -> None:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if log.exists() and text in log.read_text():
            return
        if proc.poll() is not None:
            raise AssertionError(f"process exited ({proc.returncode}) before {text!r}:\n"
                                 + log.read_text())
        time.sleep(0.05)
    raise AssertionError(f"no {text!r} within {timeout} s:\n" + log.read_text())


def helper(role: str, *args: str) -> list[str]:
    return [sys.executable, "-m", "tests.graph.bag_peers", role, *args]


def recorder(output: Path, names: list[str], log_time: str = "receive") -> list[str]:
    return [str(VENV_BIN / "bag_recorder"), "--ros-args", "-p", f"output:={output}",
            "-p", "topics:=" + json.dumps(names), "-p", f"log_time:={log_time}"]


def read_bag(path: Path):
    from escher_core.bag import BagReader
    with BagReader(path) as r:
        info = r.verify()
        msgs = list(r.messages())
    return info, msgs


# ---------------------------------------------------------------- recorder

@pytest.mark.parametrize("sig, subject, log_time", [(signal.SIGINT, "bag_recorder_sigint", "receive"),
                                                    (signal.SIGTERM, "bag_recorder_sigterm", "header")])
def test_recorder_loses_nothing_at_1khz_and_closes_on_signal(tmp_path, sig, subject, log_time):
    seconds = RECORD_SECONDS if sig == signal.SIGINT else min(RECORD_SECONDS, 2.0)
    n = int(seconds * RATE)
    bag = tmp_path / "run"
    rec_log, pub_log = tmp_path / "rec.log", tmp_path / "pub.log"
    rec = start(recorder(bag, [JOINT_STATES, MOTION_STATE], log_time), domain(subject),
                rec_log)
    pub = start(helper("publish", str(n), str(RATE)), domain(subject), pub_log)
    try:
        assert pub.wait(seconds + 60) == 0, pub_log.read_text()
        report = json.loads(pub_log.read_text().strip().splitlines()[-1])
        assert report["published"] == n and report["all_acked"], report
        assert stop(rec, sig) == 0, rec_log.read_text()
    finally:
        for p in (pub, rec):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
    assert "closed" in rec_log.read_text()
    info, msgs = read_bag(bag)
    joint = [(t, m) for topic, t, m in msgs if topic == JOINT_STATES]
    print(f"{seconds:.0f} s at {RATE:.0f} Hz: published {n}, recorded {len(joint)}, "
          f"publish wall time {report['seconds']:.3f} s")
    got = [int(m.position[0]) for _, m in joint]
    lost = json.loads(info_custom(bag)["escher.lost_messages"]).get(JOINT_STATES, 0)
    assert len(joint) + lost == n  # nothing vanishes unreported
    assert len(joint) == n, f"lost {n - len(joint)}: missing index ranges {_gaps(got, n)[:20]}"
    assert info.topics[JOINT_STATES].count == n
    # every message, in publication order, unchanged (the index is in position[0])
    assert got == list(range(n))
    assert all(len(m.name) == 38 and m.name[37] == "j37" for _, m in joint[:: max(1, n // 50)])
    log_times = [t for t, _ in joint]
    assert log_times == sorted(log_times)
    stamps = [messages.stamp_nanoseconds(m) for _, m in joint]
    if log_time == "header":  # log time = header.stamp exactly
        assert log_times == stamps
    else:  # the recorder's ROS clock at receipt (wall time here: no /clock), after the stamp
        assert all(0 <= t - s < 2_000_000_000 for t, s in zip(log_times, stamps))
        assert (log_times[-1] - log_times[0]) * 1e-9 == pytest.approx(report["seconds"], abs=0.25)
    # the publisher's offered QoS, as DDS discovery reports it (history/depth are not
    # announced over discovery: rosbag2 records the same UNKNOWN/0)
    [qos] = info.topics[JOINT_STATES].offered_qos
    assert (qos.reliability.name, qos.durability.name) == ("RELIABLE", "VOLATILE")
    # a latched state published before the recorder subscribed is recorded, as latched
    states = [m for topic, _, m in msgs if topic == MOTION_STATE]
    assert [s.behavior for s in states] == ["stand"]
    assert info.topics[MOTION_STATE].offered_qos[0].durability.name == "TRANSIENT_LOCAL"


def test_recorder_log_time_is_sim_time_with_use_sim_time(tmp_path):
    """As in the graph: use_sim_time:=true and a /clock (here 1000 s + i ms before message i):
    the log time is the recorder's sim clock at receipt, i.e. the message's tick or slightly
    later, never wall time."""
    n = 1500
    bag = tmp_path / "run"
    rec_log, pub_log = tmp_path / "rec.log", tmp_path / "pub.log"
    rec = start(recorder(bag, [JOINT_STATES]) + ["-p", "use_sim_time:=true"], domain("bag_recorder_sim_time"), rec_log)
    pub = start(helper("publish", str(n), str(RATE), "10", "--sim-clock"), domain("bag_recorder_sim_time"), pub_log)
    try:
        assert pub.wait(60) == 0, pub_log.read_text()
        assert stop(rec) == 0, rec_log.read_text()
    finally:
        for p in (pub, rec):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
    info, msgs = read_bag(bag)
    assert info.topics[JOINT_STATES].count == n
    stamps = [messages.stamp_nanoseconds(m) for _, _, m in msgs]
    lags = sorted(t - s for (_, t, _), s in zip(msgs, stamps))
    median = lags[len(lags) // 2]
    print(f"sim-time log lag: min {lags[0] / 1e6:.3f} ms, median {median / 1e6:.3f} ms, "
          f"max {lags[-1] / 1e6:.3f} ms")
    # sim time (1000 s + ...), not wall time; non-decreasing; the receipt lag is how far the
    # recorder's /clock is behind (executor scheduling): small, but not deterministic
    assert 1_000_000_000_000 <= info.start_ns and info.end_ns < 1_000_000_000_000 + 5_000_000_000
    log_times = [t for _, t, _ in msgs]
    assert log_times == sorted(log_times)
    assert lags[0] >= -10_000_000 and lags[-1] <= 2_000_000_000 and median <= 100_000_000


def info_custom(bag: Path) -> dict:
    """custom_data of the bag's metadata.yaml."""
    import yaml
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    return meta.get("custom_data") or {}


@pytest.mark.parametrize("depth", [10, 5000])
def test_recorder_stalled_one_second_reports_or_recovers(tmp_path, depth):
    """The recorder process is stopped (SIGSTOP) for 1 s in the middle of a 6 s 1 kHz stream,
    from a publisher with Fast DDS's default transport (a 512 KB shared-memory segment; the
    escher nodes' 16 MB, config/fastdds.xml, would hold the whole stall).
    With the publisher's keep-last 10 the samples DDS could not deliver are lost, and the recorder
    counts every one of them (DDS message_lost event): recorded + lost == published. With a
    keep-last 5000 publisher, reliable repair recovers all of them."""
    n = 6000
    bag = tmp_path / "run"
    domain_id = domain("bag_recorder_stall_shallow" if depth == 10 else "bag_recorder_stall_deep")
    rec_log, pub_log = tmp_path / "rec.log", tmp_path / "pub.log"
    rec = start(recorder(bag, [JOINT_STATES]), domain_id, rec_log)
    pub = start(helper("publish", str(n), str(RATE), str(depth), "--default-transport"), domain_id,
                pub_log)
    try:
        wait_for_line(rec_log, "recording /joint_states", rec)
        time.sleep(2.5)
        rec.send_signal(signal.SIGSTOP)
        time.sleep(1.0)
        rec.send_signal(signal.SIGCONT)
        assert pub.wait(60) == 0, pub_log.read_text()
        assert stop(rec) == 0, rec_log.read_text()
    finally:
        for p in (pub, rec):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGCONT)
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
    info, msgs = read_bag(bag)
    recorded = info.topics[JOINT_STATES].count
    lost = json.loads(info_custom(bag)["escher.lost_messages"]).get(JOINT_STATES, 0)
    print(f"depth {depth}: published {n}, recorded {recorded}, DDS-reported lost {lost}")
    assert recorded + lost == n
    got = [int(m.position[0]) for _, _, m in msgs]
    assert got == sorted(got) and len(set(got)) == len(got)  # in order, no duplicates
    if depth == 10:
        assert lost > 0, "a 1 s stall exceeds what DDS buffers for a keep-last 10 publisher"
        assert f"lost: {lost}" in rec_log.read_text()
    else:
        assert lost == 0 and recorded == n


def _gaps(got: list[int], n: int) -> list[tuple[int, int]]:
    """Missing index ranges (first, last) of 0..n-1."""
    have, gaps = set(got), []
    for i in range(n):
        if i not in have:
            if gaps and gaps[-1][1] == i - 1:
                gaps[-1] = (gaps[-1][0], i)
            else:
                gaps.append((i, i))
    return gaps


def test_recorder_bad_parameters_are_clear_errors(tmp_path):
    (tmp_path / "exists").mkdir()
    out = subprocess.run(recorder(tmp_path / "exists", [JOINT_STATES]), env=ros_env(domain("bag_recorder_errors")),
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 2       # a bad parameter, as every node refuses one (escher_ros.node_main)
    assert "already exists" in out.stderr and "Traceback" not in out.stderr
    out = subprocess.run(recorder(tmp_path / "new", [JOINT_STATES], "sometimes"),
                         env=ros_env(domain("bag_recorder_errors")), capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and "log_time" in out.stderr and "receive, header" in out.stderr
    assert not (tmp_path / "new").exists()


# ---------------------------------------------------------------- player

def make_replay_bag(path: Path, n: int) -> None:
    """n JointStates at 1 kHz of log time from t = 100 s, and one latched MotionState."""
    from rclpy.serialization import serialize_message
    from escher_core.bag import BagWriter, make_qos
    from escher_interfaces.msg import MotionState
    from sensor_msgs.msg import JointState

    with BagWriter(path) as w:
        w.add_topic(JOINT_STATES, "sensor_msgs/msg/JointState", [make_qos()])
        w.add_topic(MOTION_STATE, "escher_interfaces/msg/MotionState",
                    [make_qos(durability="transient_local", depth=1)])
        w.write_cdr(MOTION_STATE, 100_000_000_000,
                    serialize_message(MotionState(behavior="multi_contact", contacts=["left_hand"])))
        for i in range(n):
            m = JointState(name=["a"], position=[float(i)])
            w.write_cdr(JOINT_STATES, 100_000_000_000 + i * 1_000_000, serialize_message(m))


def test_player_replays_counts_clock_latched_and_start_paused(tmp_path):
    n, rate = 2000, 2.0
    bag = tmp_path / "replay"
    make_replay_bag(bag, n)
    domain_id = domain("bag_player")
    listen_log, play_log = tmp_path / "listen.log", tmp_path / "play.log"
    listener = start(helper("listen", str(n)), domain_id, listen_log)
    player = start([str(VENV_BIN / "bag_player"), "--ros-args", "-p", f"bag:={bag}",
                    "-p", f"rate:={rate}", "-p", "start_paused:=true",
                    "-p", "exit_when_done:=false"], domain_id, play_log)
    try:
        assert listener.wait(120) == 0, listen_log.read_text() + play_log.read_text()
    finally:
        for p in (listener, player):
            if p.poll() is None:
                stop(p, signal.SIGINT)
    got = json.loads(listen_log.read_text().strip().splitlines()[-1])
    assert got["before_resume"] == 0  # start_paused: nothing until ~/resume
    assert got["joint_state_count"] == n
    assert got["order_ok"]
    clock = got["clock"]
    assert clock["first"] >= 100_000_000_000 and clock["last"] == 100_000_000_000 + (n - 1) * 1_000_000
    assert clock["monotonic"] and clock["count"] >= n // 2
    # recorded timing at rate 2: 2 s of bag in about 1 s of wall time (never faster)
    assert got["play_wall_s"] >= 0.95 * (n - 1) * 1e-3 / rate
    assert got["play_wall_s"] < (n - 1) * 1e-3 / rate + 1.5
    assert got["latched_late_joiner"] == "multi_contact"  # transient local replayed latched


def test_player_window_and_topic_selection(tmp_path):
    bag = tmp_path / "replay"
    make_replay_bag(bag, 1000)
    domain_id = domain("bag_player_window")
    listen_log, play_log = tmp_path / "listen.log", tmp_path / "play.log"
    # 0.2 s window from 0.5 s: log times 100.5 s .. 100.7 s (exclusive) -> 200 joint states
    listener = start(helper("listen", "200"), domain_id, listen_log)
    player = start([str(VENV_BIN / "bag_player"), "--ros-args", "-p", f"bag:={bag}",
                    "-p", "start_offset:=0.5", "-p", "duration:=0.2", "-p", "start_paused:=true",
                    "-p", f"topics:=['{JOINT_STATES}']"], domain_id, play_log)
    try:
        assert player.wait(60) == 0, play_log.read_text()  # exit_when_done
        assert listener.wait(60) == 0, listen_log.read_text()
    finally:
        for p in (listener, player):
            if p.poll() is None:
                stop(p, signal.SIGINT)
    got = json.loads(listen_log.read_text().strip().splitlines()[-1])
    assert got["joint_state_count"] == 200 and got["first_index"] == 500 and got["order_ok"]
    assert got["clock"]["last"] == 100_000_000_000 + 699 * 1_000_000
    text = play_log.read_text()
    assert "playing 1 topics" in text and "published 200 messages" in text


def test_player_bad_bag_is_a_clear_error(tmp_path):
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"\x89MCAP0\r\n" + b"\0" * 100)
    out = subprocess.run([str(VENV_BIN / "bag_player"), "--ros-args", "-p", f"bag:={bad}"],
                         env=ros_env(domain("bag_player_errors")), capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and str(bad) in out.stderr and "Traceback" not in out.stderr


# ---------------------------------------------------------------- helper processes

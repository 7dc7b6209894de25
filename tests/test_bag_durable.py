"""Durable bags: streamed writing in bounded memory, and what a writer killed with SIGKILL leaves.

Real files, real processes killed with a real SIGKILL, the real recorder over real DDS. Bounds:
- writing a 150 MB bag (100 000 38-joint JointStates) grows the writer's peak RSS by less than
  MEMORY_BOUND_MB (one 1 MB chunk is in memory at a time; the old whole-file CRC pass at close
  needed twice the file), and reading it back (integrity pass + every message) as well;
- a killed writer's file gives back exactly the messages of its complete chunks, at least all
  it had flushed before the kill, in order, and `escher bag info` / `estimate` say so in one line;
- the recorder taking every topic of the demo for RECORD_SECONDS (default 10 s; the acceptance
  run is 60 s: ESCHER_BAG_DURABLE_SECONDS=60) loses no message, stays under RECORDER_RSS_MB
  (about 100 MB: rclpy, the type store, DDS histories; its own buffers are one 1 MB chunk) and
  grows by less than RECORDER_GROWTH_MB, and SIGKILLed after half of it leaves at least
  READABLE_FRACTION of that half readable (the issue: at least 25 s of 30 s).
This file is also the helper program of those tests: `python test_bag_durable.py write|copy ...`.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from escher_core.bag import BagError, BagReader, BagWriter, make_qos

REPO = Path(__file__).resolve().parents[1]
SAMPLE = REPO / "bags" / "escher_k2_estimate.mcap"
SAMPLE_MU_S = 0.39573656170330224   # `escher bag estimate` of the shipped sample
ESCHER = [sys.executable, "-m", "escher_bringup.cli", "bag"]
MEMORY_BOUND_MB = 16.0
RECORDER_RSS_MB = 160.0             # peak RSS of the recorder process
RECORDER_GROWTH_MB = 25.0           # RSS growth after the first 5 s of recording
RECORD_SECONDS = float(os.environ.get("ESCHER_BAG_DURABLE_SECONDS", "10"))
READABLE_FRACTION = 25.0 / 30.0     # of the recording before a SIGKILL


def helper(*args: str) -> list[str]:
    return [sys.executable, __file__, *args]


def joint_state_cdr(i: int) -> bytes:
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState
    return serialize_message(JointState(name=[f"joint_{k}" for k in range(38)],
                                        position=[float(i)] * 38, velocity=[0.5] * 38,
                                        effort=[0.25] * 38))


def vm_kb(field: str) -> int:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith(field + ":"):
            return int(line.split()[1])
    raise KeyError(field)


# ---------------------------------------------------------------- bounded memory

def test_writing_and_reading_150_mb_stays_in_bounded_memory(tmp_path):
    out = subprocess.run(helper("write", str(tmp_path / "big"), "100000"), capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout.strip().splitlines()[-1])
    print(report)
    assert report["bytes"] > 150e6
    assert report["write_growth_mb"] < MEMORY_BOUND_MB
    assert report["read_growth_mb"] < MEMORY_BOUND_MB
    assert report["read_messages"] == 100000


def _write_big(path: Path, n: int) -> None:
    """Writes n JointStates, closes, reads them back; prints peak-RSS growths (MB) as JSON."""
    data = joint_state_cdr(0)
    with BagWriter(path) as w:
        w.add_topic("/joint_states", "sensor_msgs/msg/JointState", [make_qos()])
        for i in range(n):
            if i == 5000:
                base = vm_kb("VmRSS")
            w.write_cdr("/joint_states", 1_000_000 * (i + 1), data)
    write_growth = (vm_kb("VmHWM") - base) / 1024
    Path("/proc/self/clear_refs").write_text("5")   # VmHWM := VmRSS (Linux)
    base = vm_kb("VmRSS")
    with BagReader(path) as r:   # the integrity pass at open reads the file as a stream
        count = sum(1 for _ in r.messages(raw=True))
    read_growth = (vm_kb("VmHWM") - base) / 1024
    print(json.dumps({"bytes": (path / f"{path.name}.mcap").stat().st_size,
                      "write_growth_mb": write_growth, "read_growth_mb": read_growth,
                      "read_messages": count}))


# ---------------------------------------------------------------- truncated files

def _chunk_ends_and_counts(mcap: Path) -> list[tuple[int, int]]:
    """(end offset, messages) of each chunk of a complete file, from its summary (mcap)."""
    from mcap.data_stream import ReadDataStream
    from mcap.reader import make_reader
    from mcap.records import Chunk, Message
    from mcap.stream_reader import breakup_chunk
    out = []
    with open(mcap, "rb") as f:
        for index in make_reader(f).get_summary().chunk_indexes:
            f.seek(index.chunk_start_offset + 9)
            chunk = Chunk.read(ReadDataStream(f))
            n = sum(isinstance(r, Message) for r in breakup_chunk(chunk))
            out.append((index.chunk_start_offset + index.chunk_length, n))
    return out


def test_cut_files_give_back_exactly_their_complete_chunks(tmp_path):
    n = 3000
    written = []
    with BagWriter(tmp_path / "b", chunk_size=64 * 1024) as w:
        w.add_topic("/joint_states", "sensor_msgs/msg/JointState", [make_qos()])
        w.add_topic("/note", "std_msgs/msg/String")
        from rclpy.serialization import serialize_message
        from std_msgs.msg import String
        for i in range(n):
            t = 1_000_000 * (i + 1)
            w.write_cdr("/joint_states", t, joint_state_cdr(i))
            written.append(("/joint_states", t))
            if i % 100 == 0:
                w.write_cdr("/note", t, serialize_message(String(data=f"note {i}")))
                written.append(("/note", t))
    mcap = tmp_path / "b" / "b.mcap"
    data = mcap.read_bytes()
    chunks = _chunk_ends_and_counts(mcap)
    assert len(chunks) > 40
    cuts = [chunks[0][0] - 1, chunks[0][0], chunks[0][0] + 5, len(data) // 3, len(data) // 2,
            chunks[-1][0] + 3, len(data) - 100]
    for cut in cuts:
        bad = tmp_path / f"cut{cut}.mcap"
        bad.write_bytes(data[:cut])
        with pytest.raises(BagError, match="truncated"):
            BagReader(bad)   # strict by default: a cut file is not silently taken for whole
        expected = sum(k for end, k in chunks if end <= cut)
        if not expected:
            with pytest.raises(BagError, match="truncated: nothing recoverable"):
                BagReader(bad, recover=True)
            continue
        with BagReader(bad, recover=True) as r:
            got = [(topic, t) for topic, t, _ in r.messages(raw=True)]
            info = r.verify()
            positions = [int(m.position[0]) for _, _, m in r.messages(["/joint_states"])]
        assert len(got) == expected == info.message_count == info.truncation.messages, cut
        assert got == written[:expected]   # the first messages written, in order, unchanged
        assert positions == list(range(len(positions)))
        assert info.truncation.readable_bytes <= cut and info.truncation.file_bytes == cut
        assert info.truncation.seconds == pytest.approx((got[-1][1] - got[0][1]) * 1e-9)
    with pytest.raises(BagError, match="nothing recoverable"):
        (tmp_path / "head.mcap").write_bytes(data[:20])
        BagReader(tmp_path / "head.mcap", recover=True)


def test_a_corrupted_chunk_in_a_cut_file_is_corrupted_not_truncated(tmp_path):
    with BagWriter(tmp_path / "b", chunk_size=64 * 1024) as w:
        w.add_topic("/joint_states", "sensor_msgs/msg/JointState")
        for i in range(1000):
            w.write_cdr("/joint_states", 1_000_000 * (i + 1), joint_state_cdr(i))
    data = bytearray((tmp_path / "b" / "b.mcap").read_bytes()[:300_000])
    data[100_000] ^= 0xFF
    (tmp_path / "bad.mcap").write_bytes(bytes(data))
    with pytest.raises(BagError, match="corrupted"):
        BagReader(tmp_path / "bad.mcap", recover=True)


def test_a_writer_killed_with_sigkill_leaves_every_flushed_message(tmp_path):
    """The writer flushes every 500 messages and says so; SIGKILL while it writes on."""
    bag = tmp_path / "killed"
    proc = subprocess.Popen(helper("write-forever", str(bag)), stdout=subprocess.PIPE, text=True)
    flushed = 0
    for line in proc.stdout:
        flushed = int(line)
        if flushed >= 20_000:
            break
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (bag / "metadata.yaml").exists()   # never closed
    with BagReader(bag, recover=True) as r:
        positions = [int(m.position[0]) for _, _, m in r.messages()]
        cut = r.truncation
    print(f"flushed {flushed}, recovered {len(positions)}: {cut.describe()}")
    assert len(positions) >= flushed
    assert positions == list(range(len(positions)))


def _write_forever(path: Path) -> None:
    with BagWriter(path, flush_period=3600.0) as w:
        w.add_topic("/joint_states", "sensor_msgs/msg/JointState")
        i = 0
        while True:
            w.write_cdr("/joint_states", 1_000_000 * (i + 1), joint_state_cdr(i))
            i += 1
            if i % 500 == 0:
                w.flush()
                print(i, flush=True)


def killed_copy(dst: Path, until_s: float | None) -> subprocess.CompletedProcess:
    """The sample's messages written by a BagWriter that is killed with SIGKILL (after a flush)
    once the log time passes until_s after the first message (None: after the last)."""
    return subprocess.run(helper("copy", str(SAMPLE), str(dst), str(until_s or 0.0)),
                          capture_output=True, text=True, timeout=300)


def _copy_then_die(src: Path, dst: Path, until_s: float) -> None:
    with BagReader(src) as r:
        info = r.info()
        w = BagWriter(dst, typestore=r.typestore)   # the sample's own type definitions
        for topic in info.topics.values():
            w.add_topic(topic.name, topic.msgtype, topic.offered_qos)
        for topic, t, data in r.messages(raw=True):
            if until_s and t > info.start_ns + until_s * 1e9:
                break
            w.write_cdr(topic, t, data)
        w.flush()
    os.kill(os.getpid(), signal.SIGKILL)


def test_cli_reads_a_killed_recording_and_says_it_was_truncated(tmp_path):
    out = killed_copy(tmp_path / "run", None)
    assert out.returncode == -signal.SIGKILL
    info = subprocess.run([*ESCHER, "info", str(tmp_path / "run")], capture_output=True, text=True,
                          timeout=300)
    assert info.returncode == 1 and "Traceback" not in info.stderr
    [line] = info.stderr.strip().splitlines()
    with BagReader(SAMPLE) as r:
        whole = r.info()
    assert "truncated" in line and f"recovered {whole.message_count} messages" in line
    assert f"{whole.duration:.3f} s" in line
    assert f"messages:  {whole.message_count}" in info.stdout
    est = subprocess.run([*ESCHER, "estimate", "--json", str(tmp_path / "run")],
                         capture_output=True, text=True, timeout=600)
    assert est.returncode == 1, est.stderr
    assert json.loads(est.stdout)["mu_s"] == SAMPLE_MU_S   # the same estimate, to the last bit
    [line] = est.stderr.strip().splitlines()
    assert line.startswith("escher bag estimate: warning: bag ") and "truncated" in line


def test_cli_estimate_on_a_recording_killed_mid_run_is_a_clear_error(tmp_path):
    with BagReader(SAMPLE) as r:
        half = r.info().duration / 2
    out = killed_copy(tmp_path / "run", half)
    assert out.returncode == -signal.SIGKILL
    est = subprocess.run([*ESCHER, "estimate", str(tmp_path / "run")], capture_output=True,
                         text=True, timeout=600)
    assert est.returncode == 1 and "Traceback" not in est.stderr
    [line] = est.stderr.strip().splitlines()
    assert "error" in line and "truncated" in line and "recovered" in line


# ---------------------------------------------------------------- the recorder, all topics

@pytest.mark.dds
def test_recorder_takes_every_demo_topic_at_1khz_in_bounded_memory_and_survives_sigkill():
    """tools/bag_durability.py: the demo's topics (sensors, effort commands, controller status at
    1 kHz; ground truth at the comms manager's 100 Hz; estimator progress, result, motion state)
    from their own processes to the real bag_recorder, then the same graph with the recorder
    SIGKILLed half way."""
    kill_after = RECORD_SECONDS / 2
    out = subprocess.run([sys.executable, str(REPO / "tools" / "bag_durability.py"),
                          "--seconds", str(RECORD_SECONDS), "--kill-after", str(kill_after),
                          "--ground-truth-rate", "100", "--domain", "60", "--json"],
                         capture_output=True, text=True, timeout=600 + 4 * RECORD_SECONDS)
    assert out.returncode == 0, out.stderr[-3000:]
    report = json.loads(out.stdout.strip().splitlines()[-1])
    complete, killed = report["complete"], report["kill"]
    print(json.dumps({"complete": {k: v for k, v in complete.items() if k != "topics"},
                      "kill": killed}, indent=1))
    assert complete["recorder_exit"] == 0
    rows = complete["topics"]
    assert len(rows) == 17 and all(r["check"] == "count" for r in rows.values())
    assert {t: r["missing"] for t, r in rows.items() if r["missing"]} == {}
    assert complete["dds_lost_total"] == 0
    assert rows["/joint_states"]["recorded"] == round(RECORD_SECONDS * 1000)
    assert complete["rss"]["peak_hwm_mb"] < RECORDER_RSS_MB
    assert complete["rss"]["growth_after_5s_mb"] < RECORDER_GROWTH_MB
    assert killed["joint_states_contiguous"]
    assert killed["joint_states_seconds"] >= READABLE_FRACTION * killed["killed_after_s"]
    assert killed["truncated"]["seconds"] >= READABLE_FRACTION * killed["killed_after_s"]
    assert killed["bag_info_exit"] == 1 and "truncated" in killed["bag_info_stderr"]


if __name__ == "__main__":
    role = sys.argv[1]
    if role == "write":
        _write_big(Path(sys.argv[2]), int(sys.argv[3]))
    elif role == "write-forever":
        _write_forever(Path(sys.argv[2]))
    elif role == "copy":
        _copy_then_die(Path(sys.argv[2]), Path(sys.argv[3]), float(sys.argv[4]))
    else:
        sys.exit(f"unknown role {role!r}; accepted: write, write-forever, copy")

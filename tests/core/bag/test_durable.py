"""Durable bags without ROS: streamed writing in bounded memory, and what a writer killed with
SIGKILL leaves (real files, real processes, a real SIGKILL; helpers in killed_writers.py).

Bounds: writing a 130 MB bag (100 000 38-joint JointStates) grows the writer's peak RSS by less
than MEMORY_BOUND_MB (one 1 MB chunk is in memory at a time; the former whole-file CRC pass at
close needed twice the file), and reading it back (integrity pass + every message) as well. A cut
or killed writer's file gives back exactly the messages of its complete chunks, at least all it
had flushed, in order and unchanged.
"""
from __future__ import annotations

import json
import signal
import subprocess
import sys

import pytest
from rclpy.serialization import serialize_message
from std_msgs.msg import String

from escher_core.bag import BagError, BagReader, BagWriter, make_qos
from tests.core.bag.killed_writers import JOINT_STATE, joint_state_cdr
from tests.core.bag.samples import JOINT_STATES

MEMORY_BOUND_MB = 16.0


def helper(*args: str) -> list[str]:
    return [sys.executable, "-m", "tests.core.bag.killed_writers", *args]


def test_writing_and_reading_130_mb_stays_in_bounded_memory(tmp_path):
    out = subprocess.run(helper("write", str(tmp_path / "big"), "100000"), capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout.strip().splitlines()[-1])
    print(report)
    assert report["bytes"] > 120e6
    assert report["write_growth_mb"] < MEMORY_BOUND_MB
    assert report["read_growth_mb"] < MEMORY_BOUND_MB
    assert report["read_messages"] == 100000


def _chunk_ends_and_counts(mcap) -> list[tuple[int, int]]:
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
        w.add_topic(JOINT_STATES, JOINT_STATE, [make_qos()])
        w.add_topic("/note", "std_msgs/msg/String")
        for i in range(n):
            t = 1_000_000 * (i + 1)
            w.write_cdr(JOINT_STATES, t, joint_state_cdr(i))
            written.append((JOINT_STATES, t))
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
            positions = [int(m.position[0]) for _, _, m in r.messages([JOINT_STATES])]
        assert len(got) == expected == info.message_count == info.truncation.messages, cut
        assert got == written[:expected]   # the first messages written, in order
        assert positions == list(range(len(positions)))   # and unchanged
        assert info.truncation.readable_bytes <= cut and info.truncation.file_bytes == cut
        assert info.truncation.seconds == pytest.approx((got[-1][1] - got[0][1]) * 1e-9)


def test_a_corrupted_chunk_in_a_cut_file_is_corrupted_not_truncated(tmp_path):
    with BagWriter(tmp_path / "b", chunk_size=64 * 1024) as w:
        w.add_topic(JOINT_STATES, JOINT_STATE)
        for i in range(1000):
            w.write_cdr(JOINT_STATES, 1_000_000 * (i + 1), joint_state_cdr(i))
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

"""escher_core.bag: MCAP bags written and read without any ROS process.

Messages are real ROS messages (tests/core/bag/samples.py). No mocks: every bag is a real file,
damaged copies are real files.
"""
from __future__ import annotations

from pathlib import Path

import pytest
from rclpy.serialization import deserialize_message, serialize_message

from escher_core.bag import (BagError, BagReader, BagWriter, Pacer, bag_info, make_qos,
                             playback_window, read_messages, record_qos, replay_qos)

from escher_interfaces.msg import FrictionEstimate
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from tests.core.bag.samples import (JOINT_STATES, LATCHED, LEFT_FT, MOTION_STATE, ODOM, PROGRESS, RIGHT_FT,
                                    _damaged, big_bag, joint_state, stamp, write_sample)


@pytest.fixture()
def sample_bag(tmp_path) -> Path:
    return tmp_path / "sample"


@pytest.fixture()
def written(sample_bag):
    return write_sample(sample_bag)


# ---------------------------------------------------------------- round trip and info

def test_round_trip_real_messages_byte_exact_and_equal(sample_bag, written):
    with BagReader(sample_bag) as r:
        raw = list(r.messages(raw=True))
        decoded = list(r.messages())
    assert [t for t, _, _ in raw] == [s[0] for s in written]
    assert [t for _, t, _ in raw] == [1_000_000_000 + k * 1_000_000 for k in range(len(written))]
    for (topic, msgtype, msg, data_in), (_, _, data), (_, _, obj) in zip(written, raw, decoded):
        assert bytes(data) == data_in, topic  # stored unchanged
        assert deserialize_message(bytes(data), type(msg)) == msg, topic
        assert obj.__msgtype__ == msgtype
    by_topic = {t: m for t, _, m in decoded}
    assert by_topic["/note"].data == "héllo bag"
    js = by_topic[JOINT_STATES]
    assert js.name[37] == "j37" and js.position[5] == pytest.approx(5.003)
    assert js.header.stamp.nanosec == 4 and js.header.frame_id == "pelvis"
    assert by_topic[LEFT_FT].wrench.force.z == 512.25
    assert by_topic[ODOM].pose.covariance[35] == pytest.approx(3.5)
    fe = by_topic[PROGRESS]
    assert (fe.hand, fe.f_t, fe.message) == ("left_hand", pytest.approx(5.7), "step 3")
    ms = by_topic[MOTION_STATE]
    assert list(ms.contacts) == ["left_hand"] and ms.contact_weights[0] == pytest.approx(0.35)
    # the rosbags object serialized again decodes in rclpy to the original: same definitions
    with BagReader(sample_bag) as r:
        for (topic, msgtype, msg, _), (_, _, obj) in zip(written, decoded):
            again = bytes(r.typestore.serialize_cdr(obj, msgtype))
            assert deserialize_message(again, type(msg)) == msg, topic


def test_write_object_through_typestore(tmp_path):
    with BagWriter(tmp_path / "b") as w:
        w.add_topic("/note", "std_msgs/String")
        String_ = w.typestore.types["std_msgs/msg/String"]
        w.write("/note", 5, String_(data="typed"))
    [(topic, t, raw)] = list(read_messages(tmp_path / "b", raw=True))
    assert (topic, t) == ("/note", 5)
    assert deserialize_message(bytes(raw), String).data == "typed"


def test_info_counts_types_duration_qos(tmp_path):
    path = big_bag(tmp_path / "big", n=3000)
    info = bag_info(path, verify=True)
    assert info.message_count == 3000 * 3 + 300
    assert info.topics[JOINT_STATES].count == 3000
    assert info.topics[RIGHT_FT].msgtype == "geometry_msgs/msg/WrenchStamped"
    assert info.topics[PROGRESS].count == 300
    assert info.start_ns == 2_000_000_000 and info.end_ns == 2_000_000_000 + 2999 * 1_000_000
    assert info.duration == pytest.approx(2.999, abs=1e-9)
    assert info.topics[JOINT_STATES].offered_qos == (make_qos(),)
    d = info.as_dict()
    assert d["topics"][JOINT_STATES] == {"type": "sensor_msgs/msg/JointState", "count": 3000}


def test_latched_qos_is_stored(sample_bag, written):
    info = bag_info(sample_bag)
    assert info.topics[MOTION_STATE].offered_qos == (LATCHED,)
    assert replay_qos(info.topics[MOTION_STATE].offered_qos).durability.name == \
        "TRANSIENT_LOCAL"
    assert replay_qos(info.topics[JOINT_STATES].offered_qos).durability.name == "VOLATILE"


def test_messages_in_log_time_order_across_chunks_and_topic_selection(tmp_path):
    """Writes out of order (two topics, times interleaved backwards) over several 1 MB chunks."""
    n = 4000
    with BagWriter(tmp_path / "b") as w:
        w.add_topic("/a", "sensor_msgs/msg/JointState")
        w.add_topic("/b", "sensor_msgs/msg/JointState")
        for i in range(n):
            w.write_cdr("/a", (n - i) * 1000, serialize_message(joint_state(i, 0)))
            w.write_cdr("/b", (n - i) * 1000 + 500, serialize_message(joint_state(i, 0)))
    assert (tmp_path / "b" / "b.mcap").stat().st_size > 2 * 2**20  # several chunks
    with BagReader(tmp_path / "b") as r:
        times = [t for _, t, _ in r.messages(raw=True)]
        assert times == sorted(times) and len(times) == 2 * n
        only_b = list(r.messages(["/b"], raw=True))
        assert {t for t, _, _ in only_b} == {"/b"} and len(only_b) == n
        pattern = list(r.messages(["/*"], raw=True))
        assert len(pattern) == 2 * n
        window = list(r.messages(["/a"], start_ns=10_000, stop_ns=20_000, raw=True))
        assert [t for _, t, _ in window] == list(range(10_000, 20_000, 1000))
        with pytest.raises(BagError, match=r"no topic '/c'.*/a, /b"):
            list(r.messages(["/c"]))


def test_bag_is_a_rosbag2_mcap(sample_bag, written):
    """What rosbag2 and Foxglove need: profile ros2, ros2msg schemas, cdr, offered_qos_profiles,
    the rosbag2 metadata record, metadata.yaml, valid CRCs (checked by the mcap library)."""
    from mcap.reader import make_reader
    from mcap.records import Chunk, DataEnd, Footer
    from mcap.stream_reader import StreamReader
    from rosbags.rosbag2 import Reader

    mcap = sample_bag / "sample.mcap"
    with open(mcap, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
        assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
        by_topic = {c.topic: c for c in summary.channels.values()}
        assert "transient_local" in by_topic[MOTION_STATE].metadata["offered_qos_profiles"]
        schema = summary.schemas[by_topic[PROGRESS].schema_id]
        assert schema.name == "escher_interfaces/msg/FrictionEstimate"
        assert b"float64 mu_s" in schema.data and b"MSG: std_msgs/Header" in schema.data
        assert [m.name for m in reader.iter_metadata()] == ["rosbag2"]
        assert sum(1 for _ in reader.iter_messages()) == 7
    with open(mcap, "rb") as f:  # walks every record and checks data-section and chunk CRCs
        assert sum(1 for _ in StreamReader(f, validate_crcs=True).records) > 7
    with open(mcap, "rb") as f:  # and every CRC was computed (0 would mean "not computed")
        records = list(StreamReader(f, emit_chunks=True).records)
    chunks = [r for r in records if isinstance(r, Chunk)]
    assert chunks and all(c.uncompressed_crc != 0 for c in chunks)
    assert [r.data_section_crc != 0 for r in records if isinstance(r, DataEnd)] == [True]
    assert [r.summary_crc != 0 for r in records if isinstance(r, Footer)] == [True]
    with Reader(sample_bag) as r:  # rosbags' rosbag2 directory reader uses metadata.yaml
        assert r.message_count == 7 and ODOM in r.topics


# ---------------------------------------------------------------- errors

def test_truncated_bags_raise_bag_error_naming_file(tmp_path):
    path = big_bag(tmp_path / "big", n=3000)
    size = (path / "big.mcap").stat().st_size
    for cut in (size // 2, size - 10, size - 40, 30):
        bad = _damaged(path, tmp_path / f"cut{cut}.mcap", cut=cut)
        with pytest.raises(BagError) as err:
            bag_info(bad, verify=True)
        assert str(bad) in str(err.value)
        assert "truncated" in str(err.value)


@pytest.mark.parametrize("where", ["chunk", "late_data", "summary"])
def test_corrupted_bytes_are_detected(tmp_path, where):
    path = big_bag(tmp_path / "big", n=3000)
    size = (path / "big.mcap").stat().st_size
    offset = {"chunk": size // 4, "late_data": size - 60_000, "summary": size - 120}[where]
    bad = _damaged(path, tmp_path / "bad.mcap", flip=offset)
    with pytest.raises(BagError, match=r"corrupted") as err:
        with BagReader(bad) as r:
            for _ in r.messages():
                pass
    assert str(bad) in str(err.value)


def test_bad_paths_and_files(tmp_path):
    with pytest.raises(BagError, match="does not exist"):
        bag_info(tmp_path / "missing")
    (tmp_path / "empty_dir").mkdir()
    with pytest.raises(BagError, match="holds no .mcap file"):
        bag_info(tmp_path / "empty_dir")
    (tmp_path / "empty.mcap").write_bytes(b"")
    with pytest.raises(BagError, match="empty"):
        bag_info(tmp_path / "empty.mcap")
    (tmp_path / "text.mcap").write_text("not a bag at all, just some text" * 10)
    with pytest.raises(BagError, match="not an MCAP file"):
        bag_info(tmp_path / "text.mcap")
    (tmp_path / "x.db3").write_bytes(b"SQLite format 3\0")
    with pytest.raises(BagError, match="not a .mcap file"):
        bag_info(tmp_path / "x.db3")


def test_writer_rejects_bad_input(tmp_path):
    write_sample(tmp_path / "b")
    with pytest.raises(BagError, match="already exists"):
        BagWriter(tmp_path / "b")
    with pytest.raises(BagError, match="parent folder"):
        BagWriter(tmp_path / "no" / "such" / "dir")
    with BagWriter(tmp_path / "c") as w:
        with pytest.raises(BagError, match="not in the type store"):
            w.add_topic("/x", "no_pkg/msg/Nothing")
        with pytest.raises(BagError, match="not of the form"):
            w.add_topic("/x", "JointState")
        with pytest.raises(BagError, match="was not added"):
            w.write_cdr("/y", 0, b"\0\1\0\0")
        w.add_topic("/x", "std_msgs/String")
        with pytest.raises(BagError, match="already added"):
            w.add_topic("/x", "std_msgs/String")
    with pytest.raises(BagError, match="already closed"):
        w.write_cdr("/x", 0, serialize_message(String(data="late")))


def test_undecodable_message_names_topic_and_time(tmp_path):
    with BagWriter(tmp_path / "b") as w:
        w.add_topic("/js", "sensor_msgs/msg/JointState")
        w.write_cdr("/js", 42, b"\x00\x01\x00\x00\xff\xff\xff\x7f")  # string length 2^31
    with BagReader(tmp_path / "b") as r:
        with pytest.raises(BagError, match=r"topic /js, t = 42 ns.*sensor_msgs/msg/JointState"):
            list(r.messages())


# ---------------------------------------------------------------- QoS and playback timing

def test_record_qos_matches_all_publishers():
    rel, be = make_qos(), make_qos(reliability="best_effort")
    assert record_qos([rel, rel]).reliability.name == "RELIABLE"
    assert record_qos([rel, be]).reliability.name == "BEST_EFFORT"
    assert record_qos([LATCHED]).durability.name == "TRANSIENT_LOCAL"
    assert record_qos([LATCHED, rel]).durability.name == "VOLATILE"
    assert record_qos([rel], depth=777).depth == 777
    with pytest.raises(ValueError, match="unknown QoS policy value 'SOMETIMES'"):
        make_qos(reliability="sometimes")


def test_pacer_rate_pause_resume():
    p = Pacer(2.0, bag0_ns=10_000_000_000, wall0=100.0)
    assert p.due(10_000_000_000) == 100.0
    assert p.due(12_000_000_000) == pytest.approx(101.0)  # 2 s of bag at rate 2 = 1 s wall
    assert p.bag_time(100.5) == 11_000_000_000
    p.pause(100.5)
    assert p.bag_time(103.0) == 11_000_000_000  # the bag clock stands still while paused
    p.resume(103.0)
    assert p.due(12_000_000_000) == pytest.approx(103.5)
    with pytest.raises(ValueError, match="rate must be > 0"):
        Pacer(0.0, 0, 0.0)


def test_playback_window(sample_bag, written):
    info = bag_info(sample_bag)
    w = playback_window(info, start_offset=0.002, duration=0.003)
    assert (w.start_ns, w.stop_ns) == (1_002_000_000, 1_005_000_000)
    assert playback_window(info).stop_ns is None
    with pytest.raises(ValueError, match="past the bag's end"):
        playback_window(info, start_offset=1.0)
    with pytest.raises(ValueError, match="duration must be >= 0"):
        playback_window(info, duration=-1.0)


def test_types_unknown_here_are_read_from_the_bags_schema(tmp_path):
    """A bag from elsewhere: its type is neither Jazzy nor escher_interfaces; the reader uses the
    ros2msg schema stored in the bag."""
    from rosbags.typesys import get_types_from_msg
    from escher_core.bag import escher_typestore

    store = escher_typestore()
    store.register(get_types_from_msg("std_msgs/Header header\nfloat64[3] xyz\nstring label",
                                      "demo_pkg/msg/Reading"))
    Reading = store.types["demo_pkg/msg/Reading"]
    Header, Time_ = store.types["std_msgs/msg/Header"], store.types["builtin_interfaces/msg/Time"]
    import numpy as np
    with BagWriter(tmp_path / "b", store) as w:
        w.add_topic("/reading", "demo_pkg/msg/Reading")
        w.write("/reading", 7, Reading(header=Header(stamp=Time_(sec=3, nanosec=4), frame_id="f"),
                                       xyz=np.array([1.0, 2.0, 3.5]), label="ok"))
    [(_, t, msg)] = list(read_messages(tmp_path / "b"))
    assert t == 7 and msg.label == "ok" and list(msg.xyz) == [1.0, 2.0, 3.5]
    assert msg.header.stamp.nanosec == 4

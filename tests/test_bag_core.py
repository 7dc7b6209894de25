"""escher_core.bag: MCAP bags written and read without any ROS process.

Messages are real ROS messages (rclpy's generated classes, serialized by rclpy's typesupport)
so the tests check that the rosbags type store, built from the .msg files, agrees byte for byte
with the compiled interfaces. No mocks: every bag is a real file, damaged copies are real files.
"""
from __future__ import annotations

import importlib.util
import json
import os
import struct
import subprocess
import sys
from pathlib import Path

import pytest
from rclpy.serialization import deserialize_message, serialize_message

from escher_core.bag import (BagError, BagReader, BagWriter, Pacer, bag_info, make_qos,
                             playback_window, read_messages, record_qos, replay_qos)

from builtin_interfaces.msg import Time
from escher_interfaces.msg import FrictionEstimate, MotionState
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import String

ESCHER = [sys.executable, "-m", "escher_bringup.cli"]
LATCHED = make_qos(durability="transient_local", depth=1)


def stamp(t_ns: int) -> Time:
    return Time(sec=t_ns // 1_000_000_000, nanosec=t_ns % 1_000_000_000)


def joint_state(i: int, t_ns: int) -> JointState:
    return JointState(header=_header(t_ns), name=[f"j{k}" for k in range(38)],
                      position=[0.001 * i + k for k in range(38)], velocity=[-0.5 * i] * 38,
                      effort=[float(k) for k in range(38)])


def _header(t_ns: int):
    from std_msgs.msg import Header
    return Header(stamp=stamp(t_ns), frame_id="pelvis")


def wrench(t_ns: int, fz: float) -> WrenchStamped:
    m = WrenchStamped(header=_header(t_ns))
    m.wrench.force.x, m.wrench.force.z, m.wrench.torque.y = 1.5, fz, -0.25
    return m


def progress(t_ns: int, k: int) -> FrictionEstimate:
    return FrictionEstimate(header=_header(t_ns), hand="left", state=FrictionEstimate.RUNNING,
                            f_t_desired=2.0 * k, f_n_desired=40.0, f_t=1.9 * k, f_n=39.5,
                            mu=1.9 * k / 39.5, mu_s=0.0, f_t_max=1.9 * k, f_n_at_max=39.5,
                            t_max=0.01 * k, elapsed=0.01 * k, slip_detected=False,
                            message=f"step {k}")


def sample_messages() -> list[tuple[str, str, object, list]]:
    """(topic, type, rclpy message, offered qos) covering std, sensor, nav and escher types."""
    odom = Odometry(header=_header(5), child_frame_id="pelvis")
    odom.pose.pose.position.z, odom.pose.pose.orientation.w = 1.02, 1.0
    odom.pose.covariance = [0.1 * k for k in range(36)]
    imu = Imu(header=_header(6))
    imu.linear_acceleration.z, imu.angular_velocity.x = 9.81, 0.003
    state = MotionState(header=_header(7), behavior="stand_manipulate", locomotion="stand",
                        manipulation="reach", attention="left_hand", contacts=["left"],
                        contact_weights=[0.35], message="contact made")
    return [
        ("/note", "std_msgs/msg/String", String(data="héllo bag"), [make_qos()]),
        ("/joint_states", "sensor_msgs/msg/JointState", joint_state(3, 4), [make_qos()]),
        ("/left_ankle_ft/wrench", "geometry_msgs/msg/WrenchStamped", wrench(8, 512.25),
         [make_qos()]),
        ("/pelvis_imu/imu", "sensor_msgs/msg/Imu", imu, [make_qos()]),
        ("/pelvis/odom", "nav_msgs/msg/Odometry", odom, [make_qos()]),
        ("/motion_manager/state", "escher_interfaces/msg/MotionState", state, [LATCHED]),
        ("/friction_estimator/progress", "escher_interfaces/msg/FrictionEstimate",
         progress(9, 3), [make_qos()]),
    ]


def write_sample(path: Path) -> list[tuple[str, str, object, bytes]]:
    """Writes sample_messages(); returns (topic, type, message, the CDR bytes written)."""
    written = []
    with BagWriter(path) as w:
        for topic, msgtype, _, qos in sample_messages():
            w.add_topic(topic, msgtype, qos)
        for k, (topic, msgtype, msg, _) in enumerate(sample_messages()):
            data = serialize_message(msg)  # CDR padding bytes are not zeroed: keep these bytes
            w.write_cdr(topic, 1_000_000_000 + k * 1_000_000, data)
            written.append((topic, msgtype, msg, data))
    return written


@pytest.fixture()
def sample_bag(tmp_path) -> Path:
    return tmp_path / "sample"


@pytest.fixture()
def written(sample_bag):
    return write_sample(sample_bag)


def big_bag(path: Path, n: int = 6000) -> Path:
    """A 1 kHz run with joint states and both ankle wrenches (several MCAP chunks)."""
    with BagWriter(path) as w:
        w.add_topic("/joint_states", "sensor_msgs/msg/JointState", [make_qos()])
        w.add_topic("/left_ankle_ft/wrench", "geometry_msgs/msg/WrenchStamped", [make_qos()])
        w.add_topic("/right_ankle_ft/wrench", "geometry_msgs/msg/WrenchStamped", [make_qos()])
        w.add_topic("/friction_estimator/progress", "escher_interfaces/msg/FrictionEstimate",
                    [make_qos()])
        for i in range(n):
            t = 2_000_000_000 + i * 1_000_000
            w.write_cdr("/joint_states", t, serialize_message(joint_state(i, t)))
            w.write_cdr("/left_ankle_ft/wrench", t, serialize_message(wrench(t, 400.0 + i % 7)))
            w.write_cdr("/right_ankle_ft/wrench", t, serialize_message(wrench(t, 380.0 - i % 5)))
            if i % 10 == 0:
                w.write_cdr("/friction_estimator/progress", t, serialize_message(progress(t, i // 10)))
    return path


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
    js = by_topic["/joint_states"]
    assert js.name[37] == "j37" and js.position[5] == pytest.approx(5.003)
    assert js.header.stamp.nanosec == 4 and js.header.frame_id == "pelvis"
    assert by_topic["/left_ankle_ft/wrench"].wrench.force.z == 512.25
    assert by_topic["/pelvis/odom"].pose.covariance[35] == pytest.approx(3.5)
    fe = by_topic["/friction_estimator/progress"]
    assert (fe.hand, fe.f_t, fe.message) == ("left", pytest.approx(5.7), "step 3")
    ms = by_topic["/motion_manager/state"]
    assert list(ms.contacts) == ["left"] and ms.contact_weights[0] == pytest.approx(0.35)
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
    assert info.topics["/joint_states"].count == 3000
    assert info.topics["/right_ankle_ft/wrench"].msgtype == "geometry_msgs/msg/WrenchStamped"
    assert info.topics["/friction_estimator/progress"].count == 300
    assert info.start_ns == 2_000_000_000 and info.end_ns == 2_000_000_000 + 2999 * 1_000_000
    assert info.duration == pytest.approx(2.999, abs=1e-9)
    assert info.topics["/joint_states"].offered_qos == (make_qos(),)
    d = info.as_dict()
    assert d["topics"]["/joint_states"] == {"type": "sensor_msgs/msg/JointState", "count": 3000}


def test_latched_qos_is_stored(sample_bag, written):
    info = bag_info(sample_bag)
    assert info.topics["/motion_manager/state"].offered_qos == (LATCHED,)
    assert replay_qos(info.topics["/motion_manager/state"].offered_qos).durability.name == \
        "TRANSIENT_LOCAL"
    assert replay_qos(info.topics["/joint_states"].offered_qos).durability.name == "VOLATILE"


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
        assert "transient_local" in by_topic["/motion_manager/state"].metadata["offered_qos_profiles"]
        schema = summary.schemas[by_topic["/friction_estimator/progress"].schema_id]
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
        assert r.message_count == 7 and "/pelvis/odom" in r.topics


# ---------------------------------------------------------------- errors

def _damaged(src: Path, dst: Path, *, cut: int | None = None, flip: int | None = None) -> Path:
    data = bytearray((src / f"{src.name}.mcap").read_bytes())
    if cut is not None:
        data = data[:cut]
    if flip is not None:
        for i in range(flip, flip + 8):
            data[i] ^= 0xA5
    dst.write_bytes(bytes(data))
    return dst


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


# ---------------------------------------------------------------- the escher bag CLI

def escher(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*ESCHER, "bag", *args], capture_output=True, text=True, timeout=120)


def test_cli_info(tmp_path):
    path = big_bag(tmp_path / "big", n=2000)
    out = escher("info", str(path))
    assert out.returncode == 0, out.stderr
    assert "/joint_states" in out.stdout and "2000" in out.stdout
    assert "duration:  1.999 s" in out.stdout
    js = escher("info", "--json", str(path))
    data = json.loads(js.stdout)
    assert data["topics"]["/left_ankle_ft/wrench"]["count"] == 2000
    assert data["message_count"] == 6200


def test_cli_damaged_bags_clear_error_no_traceback(tmp_path):
    path = big_bag(tmp_path / "big", n=2000)
    size = (path / "big.mcap").stat().st_size
    cases = {
        "truncated": _damaged(path, tmp_path / "truncated.mcap", cut=size * 2 // 3),
        "corrupted": _damaged(path, tmp_path / "corrupted.mcap", flip=size // 3),
    }
    for problem, bad in cases.items():
        for cmd in (["info"], ["info", "--no-verify"], ["plot", "-o", str(tmp_path / "p.png")]):
            out = escher(*cmd[:1], *cmd[1:], str(bad))
            assert out.returncode == 1, (cmd, out.stdout, out.stderr)
            assert "Traceback" not in out.stderr + out.stdout
            assert str(bad) in out.stderr and problem in out.stderr, out.stderr
            assert out.stderr.count("\n") == 1  # one line
    out = escher("info", str(tmp_path / "nothing_here"))
    assert out.returncode == 1 and "does not exist" in out.stderr and "Traceback" not in out.stderr


def test_cli_plot_writes_png(tmp_path):
    path = big_bag(tmp_path / "big", n=2000)
    png = tmp_path / "out.png"
    out = escher("plot", str(path), "-o", str(png))
    assert out.returncode == 0, out.stderr
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", data[16:24])
    assert width > 500 and height > 500  # three panels
    assert "/friction_estimator/progress" in out.stdout
    # nothing to plot -> clear error
    with BagWriter(tmp_path / "only_note") as w:
        w.add_topic("/note", "std_msgs/msg/String")
    out = escher("plot", str(tmp_path / "only_note"), "-o", str(png))
    assert out.returncode == 1 and "nothing to plot" in out.stderr


def test_cli_estimate_reports_missing_offline_estimator_or_runs(tmp_path):
    path = big_bag(tmp_path / "big", n=500)
    out = escher("estimate", "--json", str(path))
    assert "Traceback" not in out.stderr
    try:
        present = importlib.util.find_spec("escher_core.friction.offline") is not None
    except ModuleNotFoundError:
        present = False
    if not present:
        assert out.returncode == 3
        assert "offline estimator is not available yet" in out.stderr
    else:  # once escher_core.friction.offline exists it must give a JSON result (or BagError)
        assert out.returncode in (0, 1), out.stderr
        if out.returncode == 0:
            assert isinstance(json.loads(out.stdout), dict)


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

"""`escher bag trim`: a cut of the sample bag is a bag of its own (fresh rosbag2 metadata: counts,
topics, start, duration of what it holds), and trim never overwrites (its input or any file)."""
from __future__ import annotations

import subprocess
import sys

import yaml
from mcap.reader import make_reader

from escher_core import paths
from escher_core.bag import ros2_profile
from escher_core.bag.reader import bag_info
from escher_core.bag.trim import trim_bag
from tests.core.bag.samples import JOINT_STATES, LEFT_FT

SAMPLE = sorted((paths.repo_root() / "bags").glob("*.mcap"))[0]
ESCHER = [sys.executable, "-m", "escher_bringup.cli", "bag", "trim"]


def rosbag2_information(path) -> dict:
    with open(path, "rb") as f:
        records = [r for r in make_reader(f).iter_metadata() if r.name == ros2_profile.METADATA_RECORD]
    assert len(records) == 1, "one rosbag2 metadata record"
    return yaml.safe_load(records[0].metadata[ros2_profile.METADATA_KEY])


def test_trimmed_bag_has_its_own_metadata(tmp_path):
    whole = bag_info(SAMPLE)
    start = whole.start_ns + 2_000_000_000
    stop = start + 1_500_000_000
    out = tmp_path / "cut.mcap"
    done = trim_bag(SAMPLE, out, [JOINT_STATES, LEFT_FT], start, stop)
    cut = bag_info(out, verify=True)   # counts from reading every message
    info = rosbag2_information(out)
    assert done["messages"] == cut.message_count == info["message_count"] < whole.message_count
    recorded = {t["topic_metadata"]["name"]: t for t in info["topics_with_message_count"]}
    assert set(recorded) == set(cut.topics) == {JOINT_STATES, LEFT_FT}
    for name, topic in cut.topics.items():
        assert recorded[name]["message_count"] == topic.count > 1000   # 1 kHz for 1.5 s
        assert recorded[name]["topic_metadata"]["type"] == topic.msgtype
    assert info["starting_time"]["nanoseconds_since_epoch"] == cut.start_ns >= start
    assert info["duration"]["nanoseconds"] == cut.end_ns - cut.start_ns
    assert abs(info["duration"]["nanoseconds"] - 1.5e9) < 2e6
    assert info["files"][0]["path"] == "cut.mcap"


def test_trim_refuses_to_overwrite_and_changes_nothing(tmp_path):
    before = SAMPLE.stat()
    same = subprocess.run([*ESCHER, str(SAMPLE), "-o", str(SAMPLE)], capture_output=True, text=True, timeout=120)
    assert same.returncode == 1 and "exists" in same.stderr and "Traceback" not in same.stderr
    after = SAMPLE.stat()
    assert (after.st_size, after.st_mtime_ns) == (before.st_size, before.st_mtime_ns)

    taken = tmp_path / "taken.mcap"
    taken.write_bytes(b"someone's file")
    again = subprocess.run([*ESCHER, str(SAMPLE), "-o", str(taken)], capture_output=True, text=True, timeout=120)
    assert again.returncode == 1 and "never overwrites" in again.stderr
    assert taken.read_bytes() == b"someone's file"

    wrong = subprocess.run([*ESCHER, str(SAMPLE), "-o", str(tmp_path / "cut.bag")], capture_output=True,
                           text=True, timeout=120)
    assert wrong.returncode == 1 and ".mcap" in wrong.stderr and not (tmp_path / "cut.bag").exists()


def test_trim_to_run_keeps_the_estimation_run(tmp_path):
    out = tmp_path / "run.mcap"
    cli = subprocess.run([*ESCHER, str(SAMPLE), "-o", str(out)], capture_output=True, text=True, timeout=300)
    assert cli.returncode == 0, cli.stderr
    info = rosbag2_information(out)
    assert info["message_count"] == bag_info(out, verify=True).message_count > 0

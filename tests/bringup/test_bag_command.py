"""`escher bag info|plot|estimate`: the offline bag commands on real bags (no ROS process):
one line on stderr and exit status 1 for a bad bag, never a traceback."""
from __future__ import annotations

import json
import struct
import subprocess
import sys

import pytest

from escher_core import paths
from escher_core.bag import BagWriter
from tests.core.bag.samples import JOINT_STATES, LEFT_FT, PROGRESS, RESULT, _damaged, big_bag

ESCHER = [sys.executable, "-m", "escher_bringup.cli"]
SAMPLES = sorted((paths.repo_root() / "bags").glob("*.mcap"))


def escher(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*ESCHER, "bag", *args], capture_output=True, text=True, timeout=120)


def test_cli_info(tmp_path):
    path = big_bag(tmp_path / "big", n=2000)
    out = escher("info", str(path))
    assert out.returncode == 0, out.stderr
    assert JOINT_STATES in out.stdout and "2000" in out.stdout
    assert "duration:  1.999 s" in out.stdout
    js = escher("info", "--json", str(path))
    data = json.loads(js.stdout)
    assert data["topics"][LEFT_FT]["count"] == 2000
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
    assert PROGRESS in out.stdout
    # nothing to plot -> clear error
    with BagWriter(tmp_path / "only_note") as w:
        w.add_topic("/note", "std_msgs/msg/String")
    out = escher("plot", str(tmp_path / "only_note"), "-o", str(png))
    assert out.returncode == 1 and "nothing to plot" in out.stderr


def test_cli_estimate_of_a_bag_without_an_estimation_run_is_one_line(tmp_path):
    """A bag whose progress messages hold no usable request (step 0): exit 1, one line naming the bag."""
    path = big_bag(tmp_path / "big", n=500)
    out = escher("estimate", "--json", str(path))
    assert out.returncode == 1 and "Traceback" not in out.stderr
    assert out.stderr.count("\n") == 1 and str(path / "big.mcap") in out.stderr and "step = 0.0" in out.stderr
    error = json.loads(out.stdout)      # with --json the error is also one JSON object on stdout
    assert error["success"] is False and "step = 0.0" in error["error"]


@pytest.mark.parametrize("path", SAMPLES, ids=lambda p: p.name)
def test_bag_commands_read_the_sample(path, tmp_path):
    info = subprocess.run([sys.executable, "-m", "escher_bringup.cli", "bag", "info", str(path), "--json"],
                          capture_output=True, text=True, timeout=300)
    assert info.returncode == 0, info.stderr
    topics = json.loads(info.stdout)["topics"]
    assert topics[RESULT]["count"] == 1
    assert topics[JOINT_STATES]["count"] > 1000
    plot = subprocess.run([sys.executable, "-m", "escher_bringup.cli", "bag", "plot", str(path), "-o",
                           str(tmp_path / "p.png")], capture_output=True, text=True, timeout=300)
    assert plot.returncode == 0, plot.stderr
    assert (tmp_path / "p.png").stat().st_size > 10_000

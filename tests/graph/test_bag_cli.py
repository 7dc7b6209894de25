"""`escher bag play` into `escher bag record` over real DDS: the CLI wrappers of the player and
recorder nodes pass their options as parameters, and what one plays the other records whole."""
from __future__ import annotations

import signal
import sys
from pathlib import Path

import pytest

from escher_core.bag import BagReader
from tests.graph.support import domain
from tests.graph.test_bag_nodes import JOINT_STATES, MOTION_STATE, make_replay_bag, start, stop, wait_for_line

pytestmark = pytest.mark.dds
ESCHER = str(Path(sys.executable).parent / "escher")


def test_bag_play_into_bag_record(tmp_path):
    n = 500
    source, copy = tmp_path / "source", tmp_path / "copy"
    make_replay_bag(source, n)
    d = domain("bag_cli")
    rec_log, play_log = tmp_path / "record.log", tmp_path / "play.log"
    recorder = start([ESCHER, "bag", "record", "-o", str(copy), JOINT_STATES, MOTION_STATE], d, rec_log)
    try:
        wait_for_line(rec_log, "recording", recorder, 60)
        player = start([ESCHER, "bag", "play", str(source), "--rate", "4", "--wait-for-subscribers"], d, play_log)
        assert player.wait(120) == 0, play_log.read_text()   # exit_when_done: the CLI plays once and exits
    finally:
        status = stop(recorder, signal.SIGINT)
    assert status == 0, rec_log.read_text()
    with BagReader(copy) as bag:
        info = bag.verify()
        positions = [m.position[0] for _, _, m in bag.messages([JOINT_STATES])]
        states = [m.behavior for _, _, m in bag.messages([MOTION_STATE])]
    assert positions == [float(i) for i in range(n)], f"{len(positions)} of {n} recorded"
    assert states == ["multi_contact"]
    assert info.topics[JOINT_STATES].count == n


def test_bag_play_bad_option_is_the_nodes_clear_error(tmp_path):
    make_replay_bag(tmp_path / "source", 10)
    log = tmp_path / "play.log"
    proc = start([ESCHER, "bag", "play", str(tmp_path / "source"), "--rate", "-1"], domain("bag_cli"), log)
    assert proc.wait(60) == 2
    text = log.read_text()
    assert "rate" in text and "> 0.0" in text and "Traceback" not in text

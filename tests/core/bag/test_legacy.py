"""Bags of an older wire (escher_core.bag.legacy): the shipped sample was recorded when a hand was
named by its side and before MotionState and FrictionEstimate carried a code. Read, and replayed
as bytes, it is today's messages; a bag of today's wire passes unchanged."""
from __future__ import annotations

import numpy as np
import pytest
from escher_interfaces.msg import FrictionEstimate, MotionState
from rclpy.serialization import deserialize_message, serialize_message

from escher_core import paths
from escher_core.bag import BagReader, BagWriter
from tests.core.bag.samples import LATCHED, MOTION_STATE, PROGRESS, RESULT

SAMPLE = paths.repo_root() / "bags" / "escher_k2_estimate.mcap"


def test_the_old_spelling_is_read_as_the_contact_names():
    with BagReader(SAMPLE) as reader:
        states = [m for _, _, m in reader.messages([MOTION_STATE])]
        estimates = [m for _, _, m in reader.messages([PROGRESS, RESULT])]
    in_contact = [s for s in states if s.behavior == "multi_contact"]
    assert in_contact and all(list(s.contacts) == ["right_hand"] for s in in_contact)
    assert {e.hand for e in estimates} == {"right_hand"}


def test_replayed_bytes_are_todays_messages_with_the_recorded_values():
    with BagReader(SAMPLE) as reader:
        decoded = [m for _, _, m in reader.messages([MOTION_STATE, RESULT])]
        raw = [(t, d) for t, _, d in reader.messages([MOTION_STATE, RESULT], raw=True)]
    assert len(raw) == len(decoded)
    for (topic, data), old in zip(raw, decoded):
        msg = deserialize_message(bytes(data), MotionState if topic == MOTION_STATE else FrictionEstimate)
        assert msg.code == 0                                 # a field the recording lacked, at zero
        if topic == MOTION_STATE:
            assert (msg.behavior, list(msg.contacts), msg.message) == (old.behavior, list(old.contacts), old.message)
            assert list(msg.contact_weights) == list(old.contact_weights)
        else:
            assert (msg.hand, msg.mu_s, msg.start_time, msg.step) == ("right_hand", old.mu_s, old.start_time, old.step)


def test_a_bag_of_todays_wire_passes_unchanged(tmp_path):
    state = MotionState(behavior="multi_contact", contacts=["left_hand"], contact_weights=[0.5],
                        code=MotionState.REQUESTED, message="loading left_hand")
    data = serialize_message(state)
    with BagWriter(tmp_path / "b") as w:
        w.add_topic(MOTION_STATE, "escher_interfaces/msg/MotionState", [LATCHED])
        w.write_cdr(MOTION_STATE, 5, data)
    with BagReader(tmp_path / "b") as reader:
        [(_, _, raw)] = list(reader.messages(raw=True))
        [(_, _, msg)] = list(reader.messages())
    assert bytes(raw) == data
    assert list(msg.contacts) == ["left_hand"] and msg.code == MotionState.REQUESTED


@pytest.mark.parametrize("recorded,today", [(["right"], ["right_hand"]), (["left", "right"], ["left_hand", "right_hand"]),
                                            ([], [])])
def test_each_side_maps_to_its_hand(tmp_path, recorded, today):
    with BagWriter(tmp_path / "b") as w:
        w.add_topic(MOTION_STATE, "escher_interfaces/msg/MotionState", [LATCHED])
        state = w.typestore.types["escher_interfaces/msg/MotionState"]
        header = w.typestore.types["std_msgs/msg/Header"](
            stamp=w.typestore.types["builtin_interfaces/msg/Time"](sec=0, nanosec=5), frame_id="")
        w.write(MOTION_STATE, 5, state(header=header, behavior="multi_contact", locomotion="", manipulation="",
                                       attention="", contacts=recorded, contact_weights=np.zeros(len(recorded)),
                                       message="", code=0, gait_phase="", plan_id=0, steps_done=0,
                                       steps_planned=0))
    with BagReader(tmp_path / "b") as reader:
        [(_, _, msg)] = list(reader.messages())
    assert list(msg.contacts) == today

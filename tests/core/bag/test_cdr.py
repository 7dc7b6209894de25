"""escher_core.bag.cdr: what rclpy's serialize_message writes for an empty sequence of 8-byte
elements (MotionState.contact_weights = []) is read back, by the bag reader too; rosbags alone
refuses it ("CDR message size mismatch"). The bytes follow CDR (no padding after the empty
sequence's count); only the buffer's length is rclpy's size estimate, 4 bytes longer."""
from __future__ import annotations

import itertools
import struct

import pytest
from escher_interfaces.msg import MotionState
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.serde import SerdeError
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from escher_core.bag import BagReader, BagWriter, cdr
from escher_core.bag.typestore import escher_typestore
from tests.core.bag.samples import LATCHED, MOTION_STATE

STATE = "escher_interfaces/msg/MotionState"


def motion_state(contacts=(), weights=(), message="x", frame_id="") -> MotionState:
    msg = MotionState(behavior="stand", contacts=list(contacts), contact_weights=list(weights), message=message,
                      code=MotionState.REQUESTED)
    msg.header.frame_id = frame_id
    return msg


def test_rosbags_alone_refuses_what_rclpy_writes_for_an_empty_float64_sequence():
    data = serialize_message(motion_state())
    with pytest.raises(SerdeError, match="size mismatch"):
        escher_typestore().deserialize_cdr(data, STATE)
    assert escher_typestore().deserialize_cdr(serialize_message(motion_state(weights=[0.5])), STATE).code == 21


def test_whose_padding_is_right_the_bytes_have_none_only_the_length_is_longer():
    """CDR aligns a primitive where one is written: after the empty sequence's count (ending at
    data offset 60, 4-aligned, not 8-aligned) comes the next field at once, in rclpy's bytes as in
    rosbags'; rclpy's buffer ends 4 bytes later (its size estimate aligns the missing elements to 8)."""
    ts = escher_typestore()
    data = bytes(serialize_message(motion_state()))
    count_at = 4 + 52 + 4                            # header, header field + 4 strings, contacts count
    assert data[count_at:count_at + 4] == b"\0\0\0\0"                                # contact_weights: 0
    assert struct.unpack_from("<I", data, count_at + 4)[0] == 2                       # message "x": no padding
    ours = bytes(ts.serialize_cdr(cdr.deserialize(ts, data, STATE), STATE))
    assert len(data) == len(ours) + 4
    assert data[count_at:len(ours)] == ours[count_at:]                               # the same layout


@pytest.mark.parametrize("contacts,weights", [([], []), (["left_hand"], []), (["left_hand", "right_hand"], []),
                                              (["left_hand"], [0.25]), ([], [0.1, 0.2])])
def test_every_layout_decodes_to_rclpys_message(contacts, weights):
    ts = escher_typestore()
    for message, frame_id in itertools.product(["", "x", "abcd", "abcdefg"], ["", "w", "world"]):
        original = motion_state(contacts, weights, message, frame_id)
        data = serialize_message(original)
        msg = cdr.deserialize(ts, data, STATE)
        assert (list(msg.contacts), list(msg.contact_weights), msg.message, msg.header.frame_id, msg.code) == \
            (contacts, weights, message, frame_id, MotionState.REQUESTED)
        assert len(data) == cdr.HEADER + cdr.rclpy_size(ts, STATE, msg)                # rclpy's length, exactly
        assert deserialize_message(bytes(ts.serialize_cdr(msg, STATE)), MotionState) == original   # and back


def test_several_empty_sequences_in_one_message():
    ts = escher_typestore()
    for names, position, effort in itertools.product([[], ["a"], ["ab", "c"]], [[], [1.0]], [[], [3.0, 4.0]]):
        data = serialize_message(JointState(name=names, position=position, effort=effort))
        msg = cdr.deserialize(ts, data, "sensor_msgs/msg/JointState")
        assert (list(msg.name), list(msg.position), list(msg.velocity), list(msg.effort)) == (names, position, [], effort)


def test_any_other_length_is_still_refused():
    ts = escher_typestore()
    data = bytes(serialize_message(motion_state()))
    for bad in (data + b"\0" * 4, data + b"\0" * 8, data[:-8]):
        with pytest.raises(SerdeError):
            cdr.deserialize(ts, bad, STATE)


def test_the_bag_reader_reads_a_bag_written_with_serialize_message(tmp_path):
    with BagWriter(tmp_path / "b") as w:
        w.add_topic(MOTION_STATE, STATE, [LATCHED])
        w.write_cdr(MOTION_STATE, 5, serialize_message(motion_state(["left_hand"], [], "loading")))
        w.write_cdr(MOTION_STATE, 6, serialize_message(motion_state()))
    with BagReader(tmp_path / "b") as reader:
        msgs = [m for _, _, m in reader.messages()]
        reader.verify()
    assert [(list(m.contacts), list(m.contact_weights), m.message) for m in msgs] == \
        [(["left_hand"], [], "loading"), ([], [], "x")]


def test_rclpys_bytes_padded_to_4_as_dds_carries_them_decode_and_other_lengths_do_not():
    """A bag written with serialize_message, played over DDS and recorded again, holds rclpy's
    bytes padded to a multiple of 4 (std_msgs/String "ab": 11 -> 12 bytes; MotionState ends with
    uint32 fields since issue 13, so its length is always 4-aligned)."""
    ts = escher_typestore()
    data = bytes(serialize_message(String(data="ab")))
    assert len(data) % 4 != 0, "a layout whose rclpy length is not 4-aligned"
    padded = data + b"\0" * (-len(data) % 4)
    assert cdr.deserialize(ts, padded, "std_msgs/msg/String").data == "ab"
    with pytest.raises(SerdeError):
        cdr.deserialize(ts, padded + b"\0\0\0\0", "std_msgs/msg/String")

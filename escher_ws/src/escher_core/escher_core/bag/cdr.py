"""Decoding a message's CDR bytes (XCDR1, plain CDR) with rosbags, including what rclpy writes.

CDR aligns a primitive to its size where one is written, relative to the data after the 4-byte
encapsulation header, so an empty sequence of 8-byte elements (float64[] = []) is its uint32
count and nothing else: no padding to 8 follows it. Fast CDR (rclpy, the DDS wire) and rosbags
write and read it so; the bytes agree.

The length differs. rclpy.serialization.serialize_message (rmw_fastrtps' rmw_serialize, Jazzy)
gives the buffer the type support's size estimate, and the estimate (get_serialized_size)
aligns an empty sequence of 8-byte elements to 8 as if it had elements: the buffer ends in bytes
no field owns (4 for MotionState with contact_weights = []). rosbags' deserialize_cdr allows only
the final alignment (up to 3 bytes) after the last field and refuses the rest ("CDR message size
mismatch"). A message published over DDS has its exact length (the payload's), so this concerns
bytes serialized in Python, e.g. bags written with serialize_message.

`deserialize` accepts the bytes rosbags accepts and, besides, exactly rclpy's length.
"""
from __future__ import annotations

import struct

from rosbags.interfaces import Nodetype
from rosbags.serde import SerdeError
from rosbags.serde.utils import SIZEMAP
from rosbags.typesys.store import Typestore

HEADER = 4   # bytes of the encapsulation header (representation id, options)


def deserialize(typestore: Typestore, data, msgtype: str):
    """The rosbags message of CDR `data` of `msgtype`; SerdeError when the bytes do not decode or
    their length is neither the fields' (plus the final alignment) nor rclpy's estimate of it."""
    try:
        return typestore.deserialize_cdr(data, msgtype)
    except SerdeError as refused:
        msg = _fields(typestore, data, msgtype)
        try:
            if msg is not None and len(data) == HEADER + rclpy_size(typestore, msgtype, msg):
                return msg
        except SerdeError:
            pass
        raise refused from None


def _fields(typestore: Typestore, data, msgtype: str):
    """The message decoded field by field, whatever follows its last field; None if it does not decode."""
    if len(data) < HEADER or bytes(data[:2]) not in (b"\x00\x00", b"\x00\x01"):
        return None
    msgdef = typestore.get_msgdef(msgtype)
    decode = msgdef.deserialize_cdr_le if data[1] else msgdef.deserialize_cdr_be
    try:
        return decode(memoryview(data)[HEADER:], 0, msgdef.cls, typestore)[0]
    except (struct.error, UnicodeDecodeError, ValueError, SerdeError):
        return None


def _align(pos: int, size: int) -> int:
    return (pos + size - 1) & -size


def rclpy_size(typestore: Typestore, msgtype: str, msg, pos: int = 0) -> int:
    """The data length (after the header) rclpy's serialize_message gives `msg`: the fields as
    CDR lays them out, except that an empty sequence of primitives is aligned to its element size
    after its count (rmw_fastrtps' size estimate)."""
    for name, desc in typestore.fielddefs[msgtype][1]:
        pos = _field_size(typestore, desc, getattr(msg, name), pos)
    return pos


def _field_size(typestore: Typestore, desc, value, pos: int) -> int:
    kind, spec = desc
    if kind == Nodetype.NAME:
        return rclpy_size(typestore, spec, value, pos)
    if kind == Nodetype.BASE:
        if spec[0] == "string":
            return _align(pos, 4) + 4 + len(value.encode()) + 1
        size = SIZEMAP.get(spec[0])
        if size is None:
            raise SerdeError(f"no CDR size of {spec[0]}")
        return _align(pos, size) + size
    sub = spec[0]
    if kind == Nodetype.SEQUENCE:
        pos = _align(pos, 4) + 4                     # the count
    if sub[0] == Nodetype.BASE and sub[1][0] in SIZEMAP:
        size = SIZEMAP[sub[1][0]]
        return _align(pos, size) + len(value) * size  # aligned even when empty: the estimate's way
    for item in value:
        pos = _field_size(typestore, sub, item, pos)
    return pos

"""Bags recorded with an older wire: read as if they were recorded today, in one place.

Before the one vocabulary (escher_core.model.names) the graph named a hand by its side: "right" in
FrictionEstimate.hand and HandWrenchSetpoint.hand, ["right"] in MotionState.contacts. The bag
reader maps those to the contact names ("right_hand") as it reads, and a message whose recorded
definition lacks fields of today's (the `code` of MotionState and FrictionEstimate) gets them at
their zero value, so bag_player replays it to today's nodes. No live node accepts the old spelling.
"""
from __future__ import annotations

from rosbags.typesys.store import Typestore

from escher_core.bag import cdr
from escher_core.model import names

PACKAGE = "escher_interfaces/msg/"
HAND_FIELDS = {PACKAGE + "FrictionEstimate": "hand", PACKAGE + "HandWrenchSetpoint": "hand"}
HAND_LISTS = {PACKAGE + "MotionState": "contacts"}
TYPES = frozenset(HAND_FIELDS) | frozenset(HAND_LISTS)
CONTACT_OF_SIDE = {side: names.hand(side) for side in names.SIDES}   # "right" -> "right_hand"


def upgrade_names(msgtype: str, msg) -> bool:
    """Map the old hand spelling of `msg` (a rosbags message of `msgtype`) in place; whether any was."""
    changed = False
    field = HAND_FIELDS.get(msgtype)
    if field is not None and getattr(msg, field) in CONTACT_OF_SIDE:
        setattr(msg, field, CONTACT_OF_SIDE[getattr(msg, field)])
        changed = True
    field = HAND_LISTS.get(msgtype)
    if field is not None and any(v in CONTACT_OF_SIDE for v in getattr(msg, field)):
        setattr(msg, field, [CONTACT_OF_SIDE.get(v, v) for v in getattr(msg, field)])
        changed = True
    return changed


class Upgrader:
    """Turns the recorded messages of the legacy TYPES into today's, deserialized or as CDR bytes.

    `recorded`: the type store with the bag's own definitions; `current`: today's (the installed
    escher_interfaces). Other types pass unchanged.
    """

    def __init__(self, recorded: Typestore, current: Typestore) -> None:
        self.recorded, self.current = recorded, current
        self.same_fields = {t: recorded.fielddefs[t][1] == current.fielddefs[t][1]
                            for t in TYPES if t in recorded.fielddefs and t in current.fielddefs}

    def message(self, msgtype: str, msg):
        """A deserialized message (of the bag's definition) with today's names."""
        if msgtype in TYPES:
            upgrade_names(msgtype, msg)
        return msg

    def cdr(self, msgtype: str, data) -> bytes:
        """Recorded CDR bytes as today's definition and names serialize them. Bytes of today's
        definition pass unchanged (the old spelling came with the old definitions of MotionState
        and FrictionEstimate; only those are decoded and written again)."""
        if self.same_fields.get(msgtype, True):
            return data
        msg = cdr.deserialize(self.recorded, data, msgtype)
        upgrade_names(msgtype, msg)
        return self.current.serialize_cdr(self._convert(msg, msgtype), msgtype)

    def _convert(self, msg, msgtype: str):
        """`msg` as an object of today's `msgtype`: fields copied by name, new ones at zero."""
        cls = self.current.types[msgtype]
        values = {}
        for field, (kind, spec) in self.current.fielddefs[msgtype][1]:
            if hasattr(msg, field):
                values[field] = getattr(msg, field)
            else:
                values[field] = _zero(kind, spec)
        return cls(**values)


def _zero(kind, spec):
    """The zero value of a new field of a basic type (bool, a number, string): the only kind of
    field the legacy changes add."""
    if kind.name != "BASE":
        raise ValueError(f"a recorded message lacks a field of kind {kind.name}; only basic fields are filled in")
    base = spec[0]
    return False if base == "bool" else "" if base == "string" else 0.0 if base.startswith("float") else 0

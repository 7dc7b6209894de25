"""Table 3.1 (thesis) and the transition table: every row, every one of the 15 x 15 changes."""
from __future__ import annotations

import pytest

from escher_core.motion import BEHAVIORS, NOT_SUPPORTED, TABLE_3_1, TRANSITIONS, MotionCode, check_transition
from tests.core.motion.support import PATHS, drive, inputs

# Table 3.1 as printed in the thesis: Behavior | Locomotion | Manipulation | Attention
THESIS_TABLE = """
Fall|Fall|Slave|Slave
Freeze|Ready|Slave|Slave
Freeze Manipulate|Ready|Joint Teleop|Look
Get Up|Get Up|Slave|Slave
Idle|Idle|Slave|Slave
Multi-Contact|Multi-Contact|Multi-Contact|Look
Soft Stop|Stand|Joint Teleop|Look
Stand|Stand|Slave|Look
Stand Cartesian Teleop|Stand|Cartesian Teleop|Look
Stand Manipulate|Stand|Joint Teleop|Look
Stand Prep|Prep|Slave|Slave
Step|Step|Slave|Look
Step Manipulate|Step|Joint Teleop|Look
Walk|Walk|Slave|Look
Walk Manipulate|Walk|Joint Teleop|Look
"""


def snake(name: str) -> str:
    return name.strip().lower().replace("-", "_").replace(" ", "_")


ROWS = [tuple(snake(c) for c in line.split("|")) for line in THESIS_TABLE.strip().splitlines()]

# The legal changes (besides staying put), written out independently of the code's table.
EXPECTED_LEGAL = {
    "stand_prep": {"stand", "idle", "fall"},
    "idle": {"stand_prep", "fall"},
    "fall": {"get_up", "idle", "stand_prep"},
    "stand": {"stand_manipulate", "stand_cartesian_teleop", "freeze", "soft_stop", "stand_prep",
              "walk", "step", "fall"},
    "stand_manipulate": {"stand", "stand_cartesian_teleop", "multi_contact", "freeze_manipulate",
                         "soft_stop", "walk_manipulate", "step_manipulate", "fall"},
    "stand_cartesian_teleop": {"stand", "stand_manipulate", "freeze", "soft_stop", "fall"},
    "multi_contact": {"stand_manipulate", "fall"},
    "freeze": {"stand", "fall"},
    "freeze_manipulate": {"stand_manipulate", "freeze", "fall"},
    "soft_stop": {"stand", "stand_manipulate", "fall"},
    "walk": {"stand", "walk_manipulate", "soft_stop", "freeze", "fall"},
    "walk_manipulate": {"stand_manipulate", "walk", "soft_stop", "freeze_manipulate", "fall"},
    "step": {"stand", "soft_stop", "freeze", "fall"},
    "step_manipulate": {"stand_manipulate", "step", "soft_stop", "freeze_manipulate", "fall"},
    "get_up": {"stand", "idle", "fall"},
}
UNSUPPORTED = {"get_up"}
REACHABLE = sorted(PATHS)


def test_fifteen_behaviors_and_table_rows():
    assert len(ROWS) == 15 and set(BEHAVIORS) == {r[0] for r in ROWS}
    for behavior, loc, man, att in ROWS:
        assert TABLE_3_1[behavior] == (loc, man, att), behavior
    assert set(NOT_SUPPORTED) == UNSUPPORTED
    assert set(REACHABLE) | UNSUPPORTED == set(BEHAVIORS)


@pytest.mark.parametrize("row", ROWS, ids=[r[0] for r in ROWS])
def test_table_3_1_row_in_the_running_machines(row):
    behavior, loc, man, att = row
    if behavior in UNSUPPORTED:
        mm, _ = drive("stand")
        before = mm.output()
        reply = mm.request_behavior(behavior)
        assert not reply.success and reply.code == MotionCode.NOT_SUPPORTED and behavior in reply.message
        assert mm.output() == before
        return
    mm, _ = drive(behavior)
    out = mm.output()
    assert (out.behavior, out.locomotion, out.manipulation, out.attention) == (behavior, loc, man, att)
    assert (mm.locomotion.state, mm.manipulation.state, mm.attention.state) == (loc, man, att)
    assert out.controller_active == (behavior not in ("stand_prep", "idle", "fall"))
    if out.controller_active:
        assert out.contacts["left_foot"] == 1.0 and out.contacts["right_foot"] == 1.0
    else:
        assert out.contacts == {}


@pytest.mark.parametrize("frm", BEHAVIORS)
def test_transition_table_matrix(frm):
    """All 15 x 15 entries of the code's table against the written-out expectation."""
    for to in BEHAVIORS:
        chk = check_transition(frm, to)
        if to == frm:
            assert chk.legal and chk.how == "noop"
        else:
            assert chk.legal == (to in EXPECTED_LEGAL[frm]), (frm, to, chk)
            if not chk.legal:
                assert "illegal" in chk.reason and frm in chk.reason and to in chk.reason
    # fall is reachable from everywhere, and only by detection
    if frm != "fall":
        assert TRANSITIONS[frm]["fall"] == "detection"
    # multi_contact: only from stand_manipulate, only back to stand_manipulate (or a fall)
    assert (check_transition(frm, "multi_contact").legal and frm != "multi_contact") == (frm == "stand_manipulate")
    # complex states begin from a stable stand
    for complex_state in ("stand_manipulate", "stand_cartesian_teleop"):
        if frm == "stand":
            assert TRANSITIONS[frm][complex_state] == "stable_stand"


@pytest.mark.parametrize("frm", REACHABLE)
def test_every_request_from_a_reachable_behavior(frm):
    """Each of the 15 requests from each reachable behavior, through the running manager."""
    for to in BEHAVIORS:
        mm, clock = drive(frm)
        before = mm.output()
        reply = mm.request_behavior(to)
        success, code, message = reply.success, reply.code, reply.message
        if to == frm:
            assert success and code == MotionCode.OK and mm.output() == before
        elif to in UNSUPPORTED:
            assert not success and code == MotionCode.NOT_SUPPORTED and mm.output() == before
        elif to == "fall":
            assert not success and code == MotionCode.DETECTION_ONLY and mm.output() == before
        elif to not in EXPECTED_LEGAL[frm]:
            assert not success and code == MotionCode.ILLEGAL_TRANSITION, (frm, to, message)
            assert frm in message and to in message and mm.output() == before
        elif (frm, to) == ("stand_manipulate", "multi_contact"):
            # the legal way in is signalling a hand contact
            assert not success and code == MotionCode.NEEDS_CONTACT and "set_contact" in message
            assert mm.output() == before
            assert mm.set_contact("right_hand", True, 15.0).success and mm.behavior == "multi_contact"
        elif (frm, to) == ("multi_contact", "stand_manipulate"):
            assert success and mm.behavior == "multi_contact"   # deloading first
            clock.run(3.0, until=lambda o: o.behavior == "stand_manipulate")
            assert mm.behavior == "stand_manipulate"
        else:
            assert success, (frm, to, message)
            out = mm.output()
            assert (out.behavior, out.locomotion, out.manipulation, out.attention) == (to, *TABLE_3_1[to])


def test_fall_is_detected_from_every_balancing_behavior():
    for frm in REACHABLE:
        if frm in ("fall", "stand_prep", "idle"):
            continue
        mm, clock = drive(frm)
        clock.run(0.2, inputs(dcm=(0.5, 0.0)))
        assert mm.behavior == "fall", frm
        out = mm.output()
        assert not out.controller_active and out.contacts == {} and out.code == MotionCode.FALL_DETECTED
        assert not any(h.in_contact for h in out.hands.values())


def test_fall_detection_in_joint_hold_is_a_parameter():
    for frm in ("stand_prep", "idle"):
        mm, clock = drive(frm)
        clock.run(0.3, inputs(dcm=(0.5, 0.0)))
        assert mm.behavior == frm                      # default: not armed in joint hold
        mm, clock = drive(frm, fall_detection_in_joint_hold=True)
        clock.run(0.3, inputs(dcm=(0.5, 0.0)))
        assert mm.behavior == "fall"

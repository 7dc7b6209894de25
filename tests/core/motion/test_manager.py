"""Malformed and illegal requests: success=False, a code saying why, a message naming the problem
and what is accepted, nothing changed."""
from __future__ import annotations

import math

import pytest

from escher_core.motion import MotionCode, MotionConfig
from tests.core.motion.support import drive, ok

INVALID = MotionCode.INVALID_REQUEST


@pytest.mark.parametrize("name,expect", [
    ("jump", "unknown behavior 'jump'"), ("", "unknown behavior"), (None, "must be a string"),
    (3, "must be a string"), ("stand manipulate extra", "unknown behavior"),
])
def test_unknown_behavior(name, expect):
    mm, _ = drive("stand")
    before = mm.output()
    reply = mm.request_behavior(name)
    assert not reply.success and reply.code == INVALID and expect in reply.message
    assert mm.output() == before


def test_thesis_spelling_is_accepted():
    mm, _ = drive("stand")
    assert mm.request_behavior("Stand Manipulate").success and mm.behavior == "stand_manipulate"


@pytest.mark.parametrize("hand,in_contact,force,code,expect", [
    ("middle", True, 15.0, INVALID, "unknown hand 'middle'; accepted: left_hand, right_hand"),
    ("right", True, 15.0, INVALID, "unknown hand 'right'; accepted: left_hand, right_hand"),  # one spelling
    ("Right_Hand", True, 15.0, INVALID, "accepted: left_hand, right_hand"),
    ("", True, 15.0, INVALID, "unknown hand"),
    (None, True, 15.0, INVALID, "unknown hand"),
    ("right_hand", True, float("nan"), INVALID, "must be finite"),
    ("right_hand", True, float("inf"), INVALID, "must be finite"),
    ("right_hand", True, -5.0, INVALID, "must be >= 0 N"),
    ("right_hand", True, 500.0, MotionCode.FORCE_LIMIT, "exceeds the limit"),
    ("right_hand", True, "15", INVALID, "must be a number"),
    ("right_hand", 1, 15.0, INVALID, "in_contact must be true or false"),
    ("left_hand", False, 0.0, MotionCode.NOT_IN_CONTACT, "left_hand is not in contact"),
])
def test_malformed_contact_requests(hand, in_contact, force, code, expect):
    for state in ("stand_manipulate", "multi_contact"):
        mm, _ = drive(state)
        before = mm.output()
        reply = mm.set_contact(hand, in_contact, force)
        assert not reply.success and reply.code == code and expect in reply.message, (state, reply)
        assert mm.output() == before


def test_contact_outside_stand_manipulate_is_refused():
    for state in ("stand", "stand_prep", "soft_stop", "stand_cartesian_teleop"):
        mm, _ = drive(state)
        before = mm.output()
        reply = mm.set_contact("right_hand", True, 15.0)
        assert not reply.success and reply.code == MotionCode.WRONG_BEHAVIOR
        assert "stand_manipulate" in reply.message and mm.output() == before


def test_a_hand_load_is_looked_up_by_its_contact_name():
    mm, _ = drive("stand_manipulate")
    ok(mm.set_contact("right_hand", True, 12.0))
    assert mm.hand_load("right_hand").target_force == 12.0
    with pytest.raises(ValueError, match="accepted: left_hand, right_hand"):
        mm.hand_load("right")


def test_bad_parameters_name_the_parameter():
    with pytest.raises(ValueError, match="slip_velocity_threshold"):
        MotionConfig.load(slip_velocity_threshold=-0.1)
    with pytest.raises(ValueError, match="fall_tilt_limit"):
        MotionConfig.load(fall_tilt_limit=math.nan)
    with pytest.raises(ValueError, match="unknown motion_manager parameters"):
        MotionConfig.load(slip_threshold=0.1)
    with pytest.raises(ValueError, match="initial_behavior"):
        MotionConfig.load(initial_behavior="walk")
    with pytest.raises(ValueError, match="default_normal_force"):
        MotionConfig.load(default_normal_force=60.0)        # over max_normal_force (50 N)

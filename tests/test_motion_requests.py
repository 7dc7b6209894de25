"""Malformed and illegal requests: success=False, a reason naming the problem, nothing changed."""
from __future__ import annotations

import math

import pytest

from escher_core.motion import MotionConfig
from test_motion_helpers import drive, ok


@pytest.mark.parametrize("name,expect", [
    ("jump", "unknown behavior 'jump'"), ("", "unknown behavior"), (None, "must be a string"),
    (3, "must be a string"), ("stand manipulate extra", "unknown behavior"),
])
def test_unknown_behavior(name, expect):
    mm, _ = drive("stand")
    before = mm.output()
    success, message = mm.request_behavior(name)
    assert not success and expect in message
    assert mm.output() == before


def test_thesis_spelling_is_accepted():
    mm, _ = drive("stand")
    assert mm.request_behavior("Stand Manipulate")[0] and mm.behavior == "stand_manipulate"


@pytest.mark.parametrize("hand,in_contact,force,expect", [
    ("middle", True, 15.0, "unknown hand 'middle'"),
    ("", True, 15.0, "unknown hand"),
    (None, True, 15.0, "unknown hand"),
    ("right", True, float("nan"), "must be finite"),
    ("right", True, float("inf"), "must be finite"),
    ("right", True, -5.0, "must be >= 0 N"),
    ("right", True, 500.0, "exceeds the limit"),
    ("right", True, "15", "must be a number"),
    ("right", 1, 15.0, "in_contact must be true or false"),
    ("left", False, 0.0, "not in contact"),
])
def test_malformed_contact_requests(hand, in_contact, force, expect):
    for state in ("stand_manipulate", "multi_contact"):
        mm, _ = drive(state)
        before = mm.output()
        success, message = mm.set_contact(hand, in_contact, force)
        assert not success and expect in message, (state, message)
        assert mm.output() == before


def test_contact_outside_stand_manipulate_is_refused():
    for state in ("stand", "stand_prep", "soft_stop", "stand_cartesian_teleop"):
        mm, _ = drive(state)
        before = mm.output()
        success, message = mm.set_contact("right", True, 15.0)
        assert not success and "stand_manipulate" in message and mm.output() == before


def test_hand_aliases():
    mm, _ = drive("stand_manipulate")
    ok(mm.set_contact("Right_Hand", True, 12.0))
    assert mm.hand_load("right").target_force == 12.0


def test_bad_parameters_name_the_parameter():
    with pytest.raises(ValueError, match="slip_velocity_threshold"):
        MotionConfig(slip_velocity_threshold=-0.1)
    with pytest.raises(ValueError, match="fall_tilt_limit"):
        MotionConfig(fall_tilt_limit=math.nan)
    with pytest.raises(ValueError, match="unknown motion parameters"):
        MotionConfig.from_mapping({"slip_threshold": 0.1})
    with pytest.raises(ValueError, match="initial_behavior"):
        MotionConfig(initial_behavior="walk")

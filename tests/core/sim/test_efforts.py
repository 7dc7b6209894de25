"""The one effort-command check (sim/efforts.py) of the world and the comms manager."""
from __future__ import annotations

import math

import numpy as np
import pytest

from escher_core.sim.efforts import EffortCheck

NAMES = ["a_hip", "a_knee", "b_hip", "b_knee"]


@pytest.fixture
def check():
    return EffortCheck(NAMES)


def test_a_sequence_in_joint_order_is_taken_as_it_is(check):
    tau = check([1.0, -2.0, 3.5, 0.0])
    assert tau.dtype == float and np.array_equal(tau, [1.0, -2.0, 3.5, 0.0])


def test_named_commands_in_any_order_are_put_in_joint_order(check):
    expected = np.array([1.0, 2.0, 3.0, 4.0])
    assert np.array_equal(check([3.0, 1.0, 4.0, 2.0], ["b_hip", "a_hip", "b_knee", "a_knee"]), expected)
    assert np.array_equal(check({"b_knee": 4.0, "a_knee": 2.0, "a_hip": 1.0, "b_hip": 3.0}), expected)
    assert np.array_equal(check([1.0, 2.0, 3.0, 4.0], list(NAMES)), expected)


@pytest.mark.parametrize("efforts, names, words", [
    ([0.0] * 3, None, ["expected 4 efforts", "(3,)"]),
    ([[0.0] * 4], None, ["expected 4 efforts", "(1, 4)"]),
    ("forty", None, ["not numbers"]),
    ([0.0, math.nan, 0.0, 0.0], None, ["non-finite", "a_knee"]),
    ([0.0, 0.0, 0.0, math.inf], None, ["non-finite", "b_knee"]),
    ([0.0] * 4, ["a_hip", "a_knee", "b_hip", "nose"], ["unknown joints ['nose']", "missing joints ['b_knee']",
                                                         "exactly once"]),
    ([0.0] * 4, ["a_hip", "a_knee", "b_hip", "b_hip"], ["repeated joints ['b_hip']", "missing joints ['b_knee']"]),
    ([0.0] * 5, ["a_hip", "a_knee", "b_hip", "b_knee", "a_hip"], ["repeated joints ['a_hip']"]),
    ([0.0] * 3, NAMES, ["expected 4 efforts", "(3,)"]),
    ([0.0] * 3, ["b_hip", "a_hip", "a_knee", "b_knee"], ["4 joint names", "(3,)"]),
    ([0.0, 0.0, math.nan, 0.0], ["b_hip", "a_hip", "a_knee", "b_knee"], ["non-finite", "a_knee"]),
])
def test_malformed_commands_say_what_is_wrong(check, efforts, names, words):
    with pytest.raises(ValueError) as err:
        check(efforts, names)
    for word in words:
        assert word in str(err.value), (word, str(err.value))

"""Pushes on the simulated robot (sim/disturbances.py through EscherWorld.apply_wrench)."""
from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from escher_core.sim.disturbances import PushCode, PushRefused
from escher_core.sim.world import EscherWorld

from .helpers import hold


def _pelvis_motion(force, torque, settle, duration):
    """(x displacement m, yaw rad) of the pelvis over a push of `duration` s and as long again."""
    w = EscherWorld("standing")
    try:
        hold(w, settle)
        x0 = w.state().q[0]
        w.apply_wrench("pelvis", force, torque, duration=duration)
        hold(w, settle)
        q = w.state().q
        return q[0] - x0, p.getEulerFromQuaternion(q[3:7])[2]
    finally:
        w.close()


def test_apply_wrench_pushes_the_pelvis():
    still, _ = _pelvis_motion([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.3, 0.2)
    pushed, _ = _pelvis_motion([150.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.3, 0.2)
    assert abs(still) < 0.005  # about still without the push
    assert pushed - still > 0.005  # forward, measurably
    with EscherWorld("standing") as w, pytest.raises(ValueError, match="unknown link"):
        w.apply_wrench("no_such_link", [1, 0, 0])


def test_apply_wrench_torque_turns_the_pelvis():
    _, still = _pelvis_motion([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 0.2, 0.3)
    _, turned = _pelvis_motion([0.0, 0.0, 0.0], [0.0, 0.0, 60.0], 0.2, 0.3)
    assert abs(still) < 1e-3 and turned - still > 3e-3


@pytest.mark.parametrize("force, torque, duration, word", [
    ([1.0, 0.0], (0, 0, 0), 0.1, "3 finite numbers"), ([np.nan, 0, 0], (0, 0, 0), 0.1, "3 finite numbers"),
    ([1.0, 0, 0], (0, np.inf, 0), 0.1, "3 finite numbers"), ([1.0, 0, 0], (0, 0, 0), -0.1, "duration")])
def test_bad_pushes_are_refused(standing, force, torque, duration, word):
    with pytest.raises(ValueError, match=word):
        standing.apply_wrench("pelvis", force, torque, duration)
    assert standing.disturbances._wrenches == []


def test_a_refused_push_says_why_with_its_code_and_applies_nothing():
    with EscherWorld("standing") as w:
        for args, code, says in [(("no_such_link", [1, 0, 0]), PushCode.UNKNOWN_LINK, "unknown link or frame 'no_such_link'"),
                                 (("pelvis", [1, 0, np.nan]), PushCode.INVALID_WRENCH, "3 finite numbers"),
                                 (("pelvis", [1, 0]), PushCode.INVALID_WRENCH, "3 finite numbers"),
                                 (("pelvis", [1, 0, 0], [0, 0, 0], -0.1), PushCode.INVALID_WRENCH, "duration")]:
            with pytest.raises(PushRefused, match=says) as err:
                w.apply_wrench(*args)
            assert err.value.code == code
        assert not w.disturbances._wrenches

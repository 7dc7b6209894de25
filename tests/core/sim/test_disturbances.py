"""Pushes on the simulated robot (sim/disturbances.py through EscherWorld.apply_wrench)."""
from __future__ import annotations

import pybullet as p
import pytest

from escher_core.sim.world import EscherWorld

from .helpers import hold


def test_apply_wrench_pushes_the_pelvis():
    runs = []
    for push in (0.0, 150.0):
        w = EscherWorld("standing")
        try:
            hold(w, 0.3)
            x0 = w.state().q[0]
            w.apply_wrench("pelvis", [push, 0.0, 0.0], [0.0, 0.0, 0.0], duration=0.2)
            hold(w, 0.3)
            runs.append(w.state().q[0] - x0)
        finally:
            w.close()
    assert abs(runs[0]) < 0.005  # about still without the push
    assert runs[1] - runs[0] > 0.005  # forward, measurably
    with pytest.raises(ValueError, match="unknown link"):
        EscherWorld("standing").apply_wrench("no_such_link", [1, 0, 0])


def test_apply_wrench_torque_turns_the_pelvis():
    yaws = []
    for torque in (0.0, 60.0):
        w = EscherWorld("standing")
        try:
            hold(w, 0.2)
            w.apply_wrench("pelvis", [0.0, 0.0, 0.0], [0.0, 0.0, torque], duration=0.3)
            hold(w, 0.2)
            yaws.append(p.getEulerFromQuaternion(w.state().q[3:7])[2])
        finally:
            w.close()
    assert abs(yaws[0]) < 1e-3 and yaws[1] - yaws[0] > 3e-3

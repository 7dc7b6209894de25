"""Joint hold (sim/joint_hold.py): the stand-prep PD holds ESCHER up at other physics rates."""
from __future__ import annotations

import numpy as np
import pytest

from escher_core.sim.world import EscherWorld

from .helpers import hold, tilt


@pytest.mark.parametrize("rate", [500.0])
def test_joint_hold_stands_at_other_physics_rates(rate):
    w = EscherWorld("standing", physics_rate=rate)
    try:
        hold(w, 1.5)
        s = w.state()
        assert s.q[2] > 0.97 and tilt(s.q) < 0.03 and np.abs(s.v).max() < 0.1
    finally:
        w.close()

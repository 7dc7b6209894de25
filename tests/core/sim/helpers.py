"""Helpers of the simulator tests."""
from __future__ import annotations

import numpy as np

from escher_core.rotations import quat_to_matrix

G = 9.81


def hold(world, seconds, target=None):
    """Step `world` in joint hold (to `target`, default the scenario's hold posture) for `seconds`."""
    for _ in range(int(round(seconds * world.physics_rate))):
        world.step(world.joint_hold_efforts(target))


def tilt(q):
    """Angle (rad) between the pelvis z axis and the world z axis."""
    return float(np.arccos(np.clip(quat_to_matrix(q[3:7])[2, 2], -1, 1)))

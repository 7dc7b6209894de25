"""Ground truth (sim/ground_truth.py): the CoM against PyBullet's own links."""
from __future__ import annotations

import dataclasses

import numpy as np
import pybullet as p

from escher_core.sim.scenario import load_scenario
from escher_core.sim.world import EscherWorld

from .helpers import hold


def test_ground_truth_com_matches_pybullet_links_for_a_yawed_moving_robot():
    w = EscherWorld(dataclasses.replace(load_scenario("standing"), base_xy=(0.5, -0.3), base_yaw=1.2))
    try:
        w.apply_wrench("pelvis", [50.0, 30.0, 0.0], [0.0, 0.0, 10.0], duration=0.1)
        hold(w, 0.15)
        c, n = w.client, p.getNumJoints(w.robot, physicsClientId=w.client)
        links = p.getLinkStates(w.robot, list(range(n)), computeLinkVelocity=1, physicsClientId=c)
        pos = [p.getBasePositionAndOrientation(w.robot, physicsClientId=c)[0]] + [s[0] for s in links]
        vel = [p.getBaseVelocity(w.robot, physicsClientId=c)[0]] + [s[6] for s in links]
        m = np.array([p.getDynamicsInfo(w.robot, j, physicsClientId=c)[0] for j in range(-1, n)])
        gt = w.ground_truth()
        np.testing.assert_allclose(gt.com, m @ np.array(pos) / m.sum(), atol=2e-5)
        np.testing.assert_allclose(gt.com_velocity, m @ np.array(vel) / m.sum(), atol=2e-5)
        assert np.linalg.norm(gt.com_velocity) > 5e-3  # it is moving: the check means something
    finally:
        w.close()

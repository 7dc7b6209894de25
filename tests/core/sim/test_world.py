"""EscherWorld (sim/world.py): reset, standing in joint hold, the effort command, the box scene."""
from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from escher_core.model.postures import HAND_ON_BOX
from escher_core.sim.world import EscherWorld

from .helpers import G, hold, tilt


def test_reset_puts_the_soles_flat_on_the_ground(standing):
    w = standing
    for s in "lr":
        o, R = w.frame_pose(f"{s}_sole")
        assert abs(o[2]) < 1e-9 and R[2, 2] > 1 - 1e-9
    assert w.state().q[2] == pytest.approx(0.984, abs=2e-3)
    assert w.mass == pytest.approx(77.0, abs=1e-6)


def test_stands_in_joint_hold_and_the_ankle_forces_carry_the_weight(standing):
    w = standing
    z0 = w.state().q[2]
    hold(w, 5.0)
    s = w.state()
    assert s.time == pytest.approx(5.0)
    assert abs(s.q[2] - z0) < 0.02 and tilt(s.q) < 0.03 and np.abs(s.v).max() < 0.05
    fz = 0.0
    for side in ("left", "right"):
        f, _ = w.ankle_wrench(side)  # noisy, as the comms manager publishes it
        R = w.frame_pose(f"{side[0]}_ankle_ft")[1]
        fz += (R @ f)[2]
    assert fz == pytest.approx(w.mass * G, rel=0.02)
    # The sensors do not see the feet below them (0.3 kg each): tighter check without noise.
    fz_true = sum((w.frame_pose(f"{s[0]}_ankle_ft")[1] @ w.ankle_wrench(s, noisy=False)[0])[2] for s in ("left", "right"))
    assert fz_true == pytest.approx((w.mass - 0.6) * G, rel=0.003)


@pytest.mark.parametrize("bad, why", [
    ([0.0] * 37, "expected 38"),
    ([0.0] * 36 + [float("nan"), 0.0], "non-finite"),
    ([0.0] * 37 + [float("inf")], "non-finite"),
    ("forty", "not numbers"),
    ([[0.0] * 38], "expected 38"),
    ({"l_knee": 1.0}, "missing joints"),
])
def test_malformed_effort_raises_and_changes_nothing(standing, bad, why):
    w = standing
    hold(w, 0.05)
    before = w.state()
    with pytest.raises(ValueError, match=why):
        w.step(bad)
    after = w.state()
    assert after.time == before.time
    assert np.array_equal(after.q, before.q) and np.array_equal(after.v, before.v)
    assert np.array_equal(after.tau, before.tau)


def test_efforts_are_clamped_to_the_urdf_limits(standing):
    w = standing
    w.step(np.full(38, 1e6))
    assert np.array_equal(w.state().tau, w.effort_limits)
    named = {n: -1e6 for n in w.joint_names}
    w.step(named)
    assert np.array_equal(w.state().tau, -w.effort_limits)


def test_hand_on_box_right_palm_rests_on_the_box_top():
    w = EscherWorld("box")
    try:
        w.reset("hand_on_box")
        hold(w, 1.0, HAND_ON_BOX)
        gt = w.ground_truth()
        right, left = gt.palms["right"], gt.palms["left"]
        assert right.in_contact and not left.in_contact
        assert 2.0 < right.force[2] < 60.0  # box pushes the hand up (palm z)
        assert np.linalg.norm(right.force[:2]) < 0.5 * right.force[2]
        assert np.linalg.norm(right.slip_velocity) < 1e-3 and not right.sliding
        # the box carries part of the weight: feet (sensors, world z) + palm normal = (M - feet) g
        feet = sum((w.frame_pose(f"{s[0]}_ankle_ft")[1] @ w.ankle_wrench(s, noisy=False)[0])[2] for s in ("left", "right"))
        assert feet + right.force[2] == pytest.approx((w.mass - 0.6) * G, rel=0.005)
        o, R = w.frame_pose("r_palm")
        assert R[2, 2] > np.cos(np.radians(5))
        np.testing.assert_allclose(o, [0.42, -0.30, 1.20], atol=0.02)
        # contact points: on the pad face (palm z = 0) within the 8 x 8 cm pad
        pts = p.getContactPoints(w.robot, w.box, w.link_index("r_hand"), -1, physicsClientId=w.client)
        assert pts
        for pt in pts:
            local = R.T @ (np.array(pt[5]) - o)
            assert abs(local[2]) < 2e-3 and np.all(np.abs(local[:2]) <= 0.04 + 1e-3)
        # sole contact points at the corners of the 0.22 x 0.12 m sole, sole z = 0
        o, R = w.frame_pose("r_sole")
        pts = p.getContactPoints(w.robot, w.ground, w.link_index("r_foot"), -1, physicsClientId=w.client)
        corners = np.array([R.T @ (np.array(pt[5]) - o) for pt in pts])
        np.testing.assert_allclose(np.abs(corners), [[0.11, 0.06, 0.0]] * len(corners), atol=2e-3)
        assert len(corners) == 4
        com_xy = gt.com[:2]
        assert 0.85 < gt.com[2] < 1.15 and abs(com_xy[1]) < 0.1
    finally:
        w.close()


def test_removing_the_box_takes_the_hand_contact_away():
    w = EscherWorld("box")
    try:
        w.reset("hand_on_box")
        hold(w, 0.5, HAND_ON_BOX)
        assert w.ground_truth().palms["right"].in_contact
        w.remove_box()
        hold(w, 0.05, HAND_ON_BOX)
        right = w.ground_truth().palms["right"]
        assert not right.in_contact and abs(right.force[2]) < 1e-6
    finally:
        w.close()

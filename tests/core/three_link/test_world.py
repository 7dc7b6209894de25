"""The three-link PyBullet world (three_link/world.py): the base sensor against the arm model, and
the force inferred from it (eq. 5.3 analogue) against ground truth."""
import math

import numpy as np
import pytest

from escher_core.three_link.arm_model import ThreeLinkModel
from escher_core.three_link.world import WALL_NORMAL, ThreeLinkWorld


def test_base_sensor_at_rest_carries_the_arm_and_the_push():
    # arm held still against the wall with no normal force: the mount carries the weight only
    model = ThreeLinkModel()
    assert model.total_mass == pytest.approx(3 * 17.4 + 0.5 + 2.0 + 0.001)
    with ThreeLinkWorld(0.5, 0.3) as world:
        q, v = world.joint_state()
        world.step(model.nonlinear_effects(q, v))
        assert world.base_force() == pytest.approx([0.0, 0.0, model.total_mass * 9.81], abs=1e-6)
        assert not world.ground_truth()["in_contact"] or abs(world.ground_truth()["f_n"]) < 1e-6
        tip = world.ground_truth()["tip"]
        assert tip == pytest.approx([world.wall_x - 0.02, 0.0, 0.45], abs=1e-6)


def test_inferred_force_is_zero_off_the_wall_while_the_arm_swings():
    # torques that pull the tip away from the wall and swing the arm: no contact, so the force
    # inferred from the base sensor (eq. 5.3 analogue) must be zero although the base force
    # changes by hundreds of N with the arm's momentum
    model = ThreeLinkModel()
    with ThreeLinkWorld(0.5, 0.3) as world:
        q, v = world.joint_state()
        worst, base_swing, fastest = 0.0, 0.0, 0.0
        for i in range(400):
            tip = model.tip_position(q)
            j = model.point_jacobian(q, tip)
            tau = model.nonlinear_effects(q, v) + j.T @ (60.0 * WALL_NORMAL) \
                + np.array([-40.0, 25.0, -10.0]) * math.sin(i * 0.02)
            world.step(tau)
            q1, v1 = world.joint_state()
            f_base = world.base_force()
            f_e = model.end_effector_force(f_base, q, v, (v1 - v) / world.dt)
            assert not world.ground_truth()["in_contact"] or i < 2
            if i >= 2:
                worst = max(worst, float(np.linalg.norm(f_e)))
            base_swing = max(base_swing, float(np.linalg.norm(
                f_base - [0.0, 0.0, model.total_mass * 9.81])))
            fastest = max(fastest, float(np.abs(v1).max()))
            q, v = q1, v1
    assert fastest > 0.5 and base_swing > 50.0
    assert worst < 1e-6

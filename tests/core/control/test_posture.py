"""PostureTask (tasks/posture.py): joint PD, legs weighted low, an arm on a contact follows it."""
import numpy as np
import pytest

from escher_core.control.tasks import PostureTask
from escher_core.model.names import arm_mask, leg_mask
from escher_core.model.postures import posture_vector

from .helpers import context, solve_rows


def test_term_is_the_joint_pd_to_the_reference(model, config, moving_state):
    q, v = moving_state
    (task,) = PostureTask.for_robot(model, config)
    np.testing.assert_array_equal(task.q_ref, posture_vector(config.posture, model.joint_names))
    ctx = context(model, config, q, v)
    term = task.term(ctx)
    qdd = solve_rows(term, ctx.layout.nx)
    g = config.gains
    np.testing.assert_allclose(qdd[6:model.nv], g.posture_kp * (task.q_ref - q[7:]) - g.posture_kd * v[6:],
                               atol=1e-12)
    assert np.all(qdd[:6] == 0.0) and term.diagonal
    assert list(term.cols) == list(range(6, model.nv))


def test_an_arm_whose_hand_is_loaded_blends_to_the_legs_weight(model, config, moving_state):
    (task,) = PostureTask.for_robot(model, config)
    w = config.weights
    legs, right, left = leg_mask(model.joint_names), arm_mask(model.joint_names, "right"), \
        arm_mask(model.joint_names, "left")
    free = task.term(context(model, config, *moving_state)).weight
    np.testing.assert_array_equal(free[legs], w.posture_legs)
    np.testing.assert_array_equal(free[~legs], w.posture)
    half = task.term(context(model, config, *moving_state,
                             weights={"left_foot": 1, "right_foot": 1, "right_hand": 0.5})).weight
    np.testing.assert_allclose(half[right], 0.5 * w.posture + 0.5 * w.posture_legs)
    np.testing.assert_array_equal(half[~right], free[~right])      # the left arm keeps its posture
    assert half[right][0] == pytest.approx(0.50005)
    assert right.sum() == left.sum() == 10


def test_a_move_is_a_minimum_jerk_reference_and_a_released_group_gives_its_weight_away(model, config, moving_state):
    q, v = moving_state
    (task,) = PostureTask.for_robot(model, config)
    q0 = task.q_ref.copy()
    goal = q0 + 0.2
    task.move_to(goal, 1.0, 2.0)
    r, rd, _ = task.reference(2.0)
    np.testing.assert_allclose(r, q0 + 0.1, atol=1e-12)
    assert rd[0] == pytest.approx(1.875 * 0.2 / 2.0)
    np.testing.assert_allclose(task.reference(3.5)[0], goal)
    ctx = context(model, config, q, v, t=2.0)
    qdd = solve_rows(task.term(ctx), ctx.layout.nx)
    g = config.gains
    np.testing.assert_allclose(qdd[6:model.nv], task.reference(2.0)[2] + g.posture_kp * (r - q[7:])
                               + g.posture_kd * (rd - v[6:]), atol=1e-9)
    right = arm_mask(model.joint_names, "right")
    task.release("right_hand", 1.0)
    w = task.term(ctx).weight
    np.testing.assert_allclose(w[right], config.weights.posture_legs)
    task.hold_group("right_hand", q[7:])
    assert task.term(ctx).weight[right][0] == config.weights.posture
    np.testing.assert_allclose(task.q_ref[right], q[7:][right])
    np.testing.assert_allclose(task.q_ref[~right], goal[~right])
    with pytest.raises(ValueError, match="posture group"):
        task.release("tail", 1.0)

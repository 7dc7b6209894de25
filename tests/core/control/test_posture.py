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

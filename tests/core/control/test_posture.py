"""PostureTask (tasks/posture.py): joint PD, legs weighted low, an arm on a contact follows it, the
free arms and the neck servoed harder with an integral term."""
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
    free = task.free_joints(ctx)
    assert free.sum() == 20 + 2 and not np.any(free & leg_mask(model.joint_names))     # both arms, the neck
    kp = np.where(free, g.free_posture_kp, g.posture_kp)
    kd = np.where(free, g.free_posture_kd, g.posture_kd)
    np.testing.assert_allclose(qdd[6:model.nv], kp * (task.q_ref - q[7:]) - kd * v[6:], atol=1e-12)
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
    legs = leg_mask(model.joint_names)
    np.testing.assert_allclose(qdd[6:model.nv][legs], (task.reference(2.0)[2] + g.posture_kp * (r - q[7:])
                                                       + g.posture_kd * (rd - v[6:]))[legs], atol=1e-9)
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


def test_the_integral_adds_up_on_free_joints_only_and_is_forgotten_under_a_loaded_hand(model, config, moving_state):
    q, v = moving_state
    (task,) = PostureTask.for_robot(model, config)
    g = config.gains
    right, legs = arm_mask(model.joint_names, "right"), leg_mask(model.joint_names)
    error = task.q_ref - q[7:]
    for k in range(3):                                   # three ticks of 1 ms: two steps of dt
        task.term(context(model, config, q, v, t=1.0 + 0.001 * k))
    np.testing.assert_allclose(task.integral[right], np.clip(0.002 * error[right], -g.posture_integral_limit / g.posture_ki,
                                                               g.posture_integral_limit / g.posture_ki), atol=1e-12)
    assert np.all(task.integral[legs] == 0.0) and np.any(task.integral[right] != 0.0)
    loaded = context(model, config, q, v, t=1.003, weights={"left_foot": 1, "right_foot": 1, "right_hand": 0.5})
    qdd = solve_rows(task.term(loaded), loaded.layout.nx)
    assert np.all(task.integral[right] == 0.0)           # the loaded arm follows its contact
    np.testing.assert_allclose(qdd[6:model.nv][right], (g.posture_kp * error - g.posture_kd * v[6:])[right], atol=1e-9)
    for k in range(2000):                                # 2 s held off target: the clamp
        task.term(context(model, config, q, v, t=2.0 + 0.001 * k))
    assert np.max(np.abs(g.posture_ki * task.integral)) == pytest.approx(g.posture_integral_limit)

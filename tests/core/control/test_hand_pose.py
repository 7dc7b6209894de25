"""HandPoseTask (tasks/hand_pose.py): a free palm follows a minimum-jerk move to its commanded pose."""
import numpy as np
import pinocchio as pin
import pytest

from escher_core.control.tasks import HandPoseTask

from .helpers import context, solve_rows


def test_term_is_the_frame_pd_along_the_move(model, config, moving_state):
    q, v = moving_state
    task = next(t for t in HandPoseTask.for_robot(model, config) if t.contact == "left_hand")
    ctx = context(model, config, q, v, t=2.0)
    assert task.term(ctx) is None                              # no target, no term
    p0, R0 = model.contact_pose["left_hand"]
    R1 = pin.rpy.rpyToMatrix(0.0, 0.0, 0.3) @ R0
    task.set(p0 + [0.1, 0.0, 0.05], R1, 2.0, 1.0, (p0, R0))
    ref = task.move(2.0)
    np.testing.assert_allclose(ref.position, p0, atol=1e-12)   # starts where the palm is
    ctx = context(model, config, q, v, t=2.5)
    term = task.term(ctx)
    ref = task.move(2.5)
    g = config.gains
    qdd = solve_rows(term, ctx.layout.nx)
    acc = model.contact_J["left_hand"] @ qdd[:model.nv] + model.contact_Jdot_v["left_hand"]
    vel = model.contact_vel["left_hand"]
    want = ref.acceleration + g.hand_pose_kp * (ref.position - p0) + g.hand_pose_kd * (ref.velocity - vel[:3])
    np.testing.assert_allclose(acc[:3], want, atol=1e-6)
    assert ref.position[0] - p0[0] == pytest.approx(0.05)      # half way at half time (min jerk)
    np.testing.assert_allclose(task.move(3.5).rotation, R1, atol=1e-12)
    assert set(term.cols) <= set(task.columns(ctx.layout))


def test_no_term_on_a_loaded_hand_and_bad_targets_are_refused(model, config, moving_state):
    q, v = moving_state
    task = next(t for t in HandPoseTask.for_robot(model, config) if t.contact == "right_hand")
    p0, R0 = model.contact_pose["right_hand"]
    task.set(p0, R0, 0.0, 1.0, (p0, R0))
    loaded = context(model, config, q, v, weights={"left_foot": 1, "right_foot": 1, "right_hand": 1})
    assert task.term(loaded) is None and task.columns(loaded.layout) is None
    with pytest.raises(ValueError, match="finite"):
        task.set([np.nan, 0, 0], R0, 0.0, 1.0, (p0, R0))
    with pytest.raises(ValueError, match="rotation matrix"):
        task.set(p0, 2 * R0, 0.0, 1.0, (p0, R0))

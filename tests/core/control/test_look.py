"""LookTask (tasks/look.py): the neck turns the head's x axis to the target."""
import math

import numpy as np
import pytest

from escher_core.control.tasks import LookTask
from escher_core.control.tasks.look import gaze_error
from escher_core.model.names import HEAD_FRAME, NECK_JOINTS

from .helpers import context, solve_rows


def test_gaze_error_is_the_rotation_onto_the_target():
    R = np.eye(3)
    e = gaze_error(np.zeros(3), R, [1.0, 1.0, 0.0])            # 45 deg to the left
    np.testing.assert_allclose(e, [0.0, 0.0, math.pi / 4], atol=1e-12)
    e = gaze_error(np.zeros(3), R, [1.0, 0.0, -1.0])           # 45 deg down: + about y
    np.testing.assert_allclose(e, [0.0, math.pi / 4, 0.0], atol=1e-12)
    np.testing.assert_allclose(gaze_error(np.zeros(3), R, [2.0, 0.0, 0.0]), 0.0)


def test_term_uses_the_neck_only_and_turns_the_head_towards_the_target(model, config, moving_state):
    q, v = moving_state
    (task,) = LookTask.for_robot(model, config)
    ctx = context(model, config, q, v)
    assert task.term(ctx) is None
    p, R = model.frame_placement(HEAD_FRAME)
    target = p + R @ np.array([1.0, 0.5, -0.3])
    task.set(target)
    term = task.term(ctx)
    assert sorted(term.cols) == sorted(6 + model.joint_names.index(j) for j in NECK_JOINTS)
    qdd = solve_rows(term, ctx.layout.nx)
    e = gaze_error(p, R, target)
    assert np.linalg.norm(e) > 0.3
    _, _, J, jdot_v, vel = model.frame_motion(HEAD_FRAME)
    alpha = J[3:] @ qdd[:model.nv] + jdot_v[3:]
    want = config.gains.look_kp * e - config.gains.look_kd * vel[3:]
    # the two neck joints cannot roll the head: the part of alpha off the head's x axis is met
    x = R[:, 0]
    off = lambda a: a - (a @ x) * x   # noqa: E731
    assert np.linalg.norm(off(alpha) - off(want)) < 0.05 * np.linalg.norm(off(want))
    with pytest.raises(ValueError, match="finite"):
        task.set([np.inf, 0.0, 0.0])

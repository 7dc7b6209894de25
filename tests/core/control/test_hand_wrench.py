"""HandWrenchTask (tasks/hand_wrench.py): the palm's wrench (its pyramid forces summed) = the setpoint."""
import numpy as np
import pytest

from escher_core.contact import pyramid as pyr
from escher_core.control.tasks import HandWrenchTask

from .helpers import context

LOADED = {"left_foot": 1.0, "right_foot": 1.0, "right_hand": 1.0}


def _task(model, config, hand="right_hand"):
    return next(t for t in HandWrenchTask.for_robot(model, config) if t.contact == hand)


def test_one_task_per_hand(model, config):
    assert sorted(t.contact for t in HandWrenchTask.for_robot(model, config)) == ["left_hand", "right_hand"]


def test_no_term_without_setpoint_or_while_the_hand_is_not_loaded(model, config, moving_state):
    task = _task(model, config)
    assert task.term(context(model, config, *moving_state, weights=LOADED)) is None     # no setpoint
    task.set([0.0, 0.0, 15.0])
    feet_only = context(model, config, *moving_state)
    assert task.term(feet_only) is None and task.columns(feet_only.layout) is None
    assert task.term(context(model, config, *moving_state, weights=LOADED)) is not None


def test_term_asks_the_palm_wrench_to_be_the_setpoint(model, config, moving_state):
    """The term is on the palm's wrench variables (QpLayout: [f; m about the palm origin], palm
    frame): its residual is the wrench of the palm's pyramid forces (eq. 3.8) minus the setpoint."""
    ctx = context(model, config, *moving_state, weights=LOADED)
    ctx.contacts["right_hand"].mu = 0.4
    task = _task(model, config)
    task.set([3.0, -1.0, 20.0], [0.1, 0.0, 0.0], scale=0.5)
    term = task.term(ctx)
    np.testing.assert_array_equal(term.cols, ctx.layout.wrench_cols("right_hand"))
    assert term.diagonal
    # the palm wrench of some pyramid forces of the mu = 0.4 pyramid, moments about the palm origin
    rho = np.random.default_rng(2).uniform(0.0, 5.0, 16)
    points = model.contacts["right_hand"].points
    forces = pyr.point_forces(rho, pyr.pyramid_basis(0.4))
    wrench = np.concatenate([forces.sum(0), np.cross(points, forces).sum(0)])
    x = np.zeros(ctx.layout.nx)
    x[ctx.layout.wrench("right_hand")] = wrench
    np.testing.assert_allclose(term.A * x[term.cols] - term.b, wrench - [3.0, -1.0, 20.0, 0.1, 0.0, 0.0],
                               atol=1e-12)
    np.testing.assert_array_equal(term.b, [3.0, -1.0, 20.0, 0.1, 0.0, 0.0])
    w = config.weights
    np.testing.assert_allclose(term.weight, 0.5 * np.array([w.hand_wrench] * 3 + [w.hand_torque] * 3))


@pytest.mark.parametrize("force, scale, word", [([0, 0, np.nan], 1.0, "finite"), ([0, 0, 5], 1.5, "[0, 1]"),
                                                ([0, 0, 5], -0.1, "[0, 1]")])
def test_bad_setpoint_is_refused_and_changes_nothing(model, config, force, scale, word):
    task = _task(model, config)
    task.set([0.0, 0.0, 10.0], scale=0.8)
    with pytest.raises(ValueError) as err:
        task.set(force, scale=scale)
    assert word in str(err.value)
    np.testing.assert_array_equal(task.wrench, [0, 0, 10.0, 0, 0, 0])
    assert task.scale == 0.8

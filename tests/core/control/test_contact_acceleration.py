"""ContactAccelerationTask (tasks/contact_acceleration.py): a loaded contact does not accelerate."""
import numpy as np
import pytest

from escher_core.control.tasks import ContactAccelerationTask

from .helpers import context, solve_rows

HAND_LOADED = {"left_foot": 1.0, "right_foot": 1.0, "right_hand": 1.0}


def test_one_task_per_contact_with_a_term_only_while_loaded(model, config, moving_state):
    tasks = {t.contact: t for t in ContactAccelerationTask.for_robot(model, config)}
    assert set(tasks) == set(model.contacts)
    ctx = context(model, config, *moving_state)               # feet only
    assert tasks["right_hand"].term(ctx) is None and tasks["right_hand"].columns(ctx.layout) is None
    assert tasks["left_foot"].term(ctx) is not None


@pytest.mark.parametrize("contact", ["left_foot", "right_hand"])
def test_term_asks_zero_acceleration_with_damping(model, config, moving_state, contact):
    ctx = context(model, config, *moving_state, weights=HAND_LOADED)
    task = next(t for t in ContactAccelerationTask.for_robot(model, config) if t.contact == contact)
    term = task.term(ctx)
    qdd = solve_rows(term, ctx.layout.nx)[:model.nv]
    acc = model.contact_J[contact] @ qdd + model.contact_Jdot_v[contact]
    vel = model.contact_vel[contact]
    assert np.linalg.norm(vel) > 0.05
    np.testing.assert_allclose(acc, -config.gains.contact_kd * vel, atol=1e-8)
    assert set(term.cols) == set(task.columns(ctx.layout))
    # columns: where the contact's Jacobian can be nonzero, which holds all of it
    others = np.setdiff1d(np.arange(model.nv), term.cols)
    assert not np.any(model.contact_J[contact][:, others])


def test_weight_scales_with_the_contacts_task_scale_down_to_a_floor(model, config, moving_state):
    ctx = context(model, config, *moving_state, weights=HAND_LOADED)
    task = next(t for t in ContactAccelerationTask.for_robot(model, config) if t.contact == "right_hand")
    assert task.term(ctx).weight == config.weights.contact
    ctx.contacts["right_hand"].task_scale = 0.25
    assert task.term(ctx).weight == pytest.approx(0.25 * config.weights.contact)
    ctx.contacts["right_hand"].task_scale = 0.0
    assert task.term(ctx).weight == pytest.approx(1e-3 * config.weights.contact)

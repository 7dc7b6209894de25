"""The task interface (tasks/base.py) and the controller's task list (tasks.TASKS): every task
answers term(ctx) from the same context, and its term stays inside the columns it declared for
the QP's sparsity (else the QP would silently drop part of it)."""
import numpy as np
import pytest

from escher_core.control import MomentumController
from escher_core.control.tasks import TASKS, CostTerm, Task

from .helpers import context

LAYOUTS = [{"left_foot": 1.0, "right_foot": 1.0},
           {"left_foot": 1.0, "right_foot": 1.0, "right_hand": 0.5},
           {"right_foot": 1.0, "left_hand": 1.0, "right_hand": 1.0},
           {"left_foot": 1.0, "right_foot": 1.0, "left_hand": 1.0, "right_hand": 1.0}]


@pytest.fixture
def tasks(model, config):
    out = [t for cls in TASKS for t in cls.for_robot(model, config)]
    for t in out:
        if t.name.startswith("hand_wrench."):
            t.set([1.0, 2.0, 20.0])
    return out


def test_every_task_has_the_interface_and_a_unique_name(tasks):
    assert all(isinstance(t, Task) for t in tasks)
    names = [t.name for t in tasks]
    assert len(set(names)) == len(names) and all(names)
    assert names[:4] == ["dcm", "angular_momentum", "pelvis_orientation", "posture"]
    assert [n for n in names if n.startswith("contact_acceleration.")] == [
        "contact_acceleration.left_foot", "contact_acceleration.right_foot",
        "contact_acceleration.left_hand", "contact_acceleration.right_hand"]


@pytest.mark.parametrize("weights", LAYOUTS)
def test_each_term_stays_inside_its_declared_columns(model, config, moving_state, tasks, weights):
    ctx = context(model, config, *moving_state, weights=weights)
    for t in tasks:
        t.activate(ctx)
    answered = 0
    for t in tasks:
        cols, term = t.columns(ctx.layout), t.term(ctx)
        if cols is None:
            assert term is None, t.name
            continue
        if term is None:
            continue
        answered += 1
        assert isinstance(term, CostTerm)
        assert set(np.asarray(term.cols).tolist()) <= set(np.asarray(cols).tolist()), t.name
        assert np.all(np.asarray(term.cols) < ctx.layout.nx)
        rows = term.A.shape[0] if not term.diagonal else len(term.cols)
        assert term.b.shape == (rows,) and np.all(np.isfinite(term.b)) and np.all(np.isfinite(term.A))
    # the four whole-body tasks, one contact task per loaded contact, one wrench task per loaded hand
    hands = sum(h in ctx.layout.contacts for h in ("left_hand", "right_hand"))
    assert answered == 4 + len(ctx.layout.contacts) + hands


def test_the_controller_runs_exactly_the_registered_tasks(model, config):
    ctrl = MomentumController(model, config)
    assert list(ctrl.tasks) == [t.name for cls in TASKS for t in cls.for_robot(model, config)]

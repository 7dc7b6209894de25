"""Helpers of the controller tests: a TaskContext from a real model state."""
from __future__ import annotations

import numpy as np

from escher_core.control import MomentumController
from escher_core.control import contacts as contact_set
from escher_core.control.tasks import QpLayout, TaskContext


def context(model, config, q, v, weights=None, t=0.0) -> TaskContext:
    """The context of one tick at (q, v): the model updated there, contacts loaded with `weights`
    (default: both feet), the layout of the loaded contacts."""
    model.update(q, v)
    contacts = contact_set.make_contacts(model, config)
    contact_set.set_weights(contacts, weights if weights is not None else {"left_foot": 1.0, "right_foot": 1.0})
    return TaskContext(model, QpLayout(model.nv, contact_set.active(contacts)), t, config, contacts)


def solve_rows(term, nx) -> np.ndarray:
    """An x (nx,) that makes the term's rows exact (minimum norm), zero off its columns."""
    A = np.diag(term.A) if term.diagonal else term.A
    x = np.zeros(nx)
    x[term.cols] = np.linalg.lstsq(A, term.b, rcond=None)[0]
    return x


def controller_on_box(box_state, hand_weight=1.0) -> MomentumController:
    """A controller active at the box-scene state, posture HAND_ON_BOX, the right hand loaded."""
    q, v, t = box_state
    c = MomentumController()
    c.set_posture_reference("hand_on_box")
    c.activate(q, v, t)
    c.set_contact_weights({"right_hand": hand_weight})
    return c

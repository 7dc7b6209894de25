"""The one task interface of the whole-body QP (the pattern of pink's Task: every task answers the
same question from the same context object).

    class MyTask(Task):
        name = "my_task"
        def columns(self, layout):  -> the columns of x its term covers (None: no term here)
        def term(self, ctx):        -> CostTerm | None for this tick

A term is the weighted least-squares cost  w * || A x[cols] - b ||^2  over a fixed set of columns of
x = [qdd (nv); w (the 6-D wrench of each loaded contact, contact frame)]. `columns(layout)` must
cover every column `term()` can use under that layout.
"""
from __future__ import annotations

import abc
from dataclasses import dataclass

import numpy as np

WRENCH = 6        # entries of a contact wrench in x


class QpLayout:
    """x = [qdd (nv); w of contacts[0] (6); w of contacts[1]; ...]: w is a loaded contact's wrench
    [force (N); moment about the contact frame origin (N m)] in the contact frame (control/qp.py:
    the same set as the thesis' rho >= 0, eq. 3.8 and 4.4)."""

    def __init__(self, nv: int, contacts: tuple[str, ...]):
        self.nv = nv
        self.contacts = tuple(contacts)
        self.nx = nv + WRENCH * len(self.contacts)
        self._slices = {c: slice(nv + i * WRENCH, nv + (i + 1) * WRENCH) for i, c in enumerate(self.contacts)}
        self.qdd_cols = np.arange(nv)

    def wrench(self, contact: str) -> slice:
        """Slice of x holding the contact's wrench."""
        return self._slices[contact]

    def wrench_cols(self, contact: str) -> np.ndarray:
        s = self._slices[contact]
        return np.arange(s.start, s.stop)


@dataclass
class CostTerm:
    """w * || A x[cols] - b ||^2  (w a scalar or one weight per row).

    With diagonal=True, A is the (len(cols),) diagonal of a square matrix (one row per column).
    """

    cols: np.ndarray
    A: np.ndarray
    b: np.ndarray
    weight: float | np.ndarray
    diagonal: bool = False


@dataclass
class TaskContext:
    """What every task reads in one tick (the same object for all of them)."""

    model: object        # escher_core.model.RobotModel after update(q, v) of this tick
    layout: QpLayout     # the tick's QP variable: its contacts are the active ones, in order
    t: float             # s, the tick's time
    config: object       # escher_core.control.config.ControllerConfig: weights and gains, read each tick
    contacts: dict       # contact name -> control.contacts.Contact (every contact, active or not)


class Task(abc.ABC):
    """One cost term of the QP (eq. 3.9). Subclasses set `name` and implement columns() and term()."""

    name: str = ""

    @classmethod
    def for_robot(cls, model, config) -> list["Task"]:
        """The instances the controller runs for this robot (one by default; a task per contact
        returns one per contact of `model`)."""
        return [cls()]

    @abc.abstractmethod
    def columns(self, layout: QpLayout) -> np.ndarray | None:
        """Columns of x the term may use under `layout`; None when the task has no term there."""

    @abc.abstractmethod
    def term(self, ctx: TaskContext) -> CostTerm | None:
        """This tick's cost term, or None (nothing to ask this tick)."""

    def activate(self, ctx: TaskContext) -> None:
        """The handover from joint hold: take the current state as the reference (default: none)."""

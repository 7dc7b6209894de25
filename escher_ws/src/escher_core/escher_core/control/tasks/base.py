"""Layout of the QP variable and the cost-term record shared by the tasks."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from escher_core.contact.pyramid import N_BASIS


class QpLayout:
    """x = [qdd (nv); rho of contacts[0] (n_points*4); rho of contacts[1]; ...]."""

    def __init__(self, nv: int, contacts: tuple[str, ...], n_points: int = 4):
        self.nv = nv
        self.contacts = tuple(contacts)
        self.n_rho_per_contact = n_points * N_BASIS
        self.n_rho = self.n_rho_per_contact * len(self.contacts)
        self.nx = nv + self.n_rho
        self._slices = {c: slice(nv + i * self.n_rho_per_contact, nv + (i + 1) * self.n_rho_per_contact)
                        for i, c in enumerate(self.contacts)}

    def rho(self, contact: str) -> slice:
        """Slice of x holding contact's rho."""
        return self._slices[contact]

    def rho_cols(self, contact: str) -> np.ndarray:
        s = self._slices[contact]
        return np.arange(s.start, s.stop)

    @property
    def qdd_cols(self) -> np.ndarray:
        return np.arange(self.nv)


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

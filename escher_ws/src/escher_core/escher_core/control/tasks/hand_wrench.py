"""Desired hand wrench (thesis 4.3.2): sum of the palm's pyramid forces = setpoint, palm frame.

In the palm frame the map rho -> [force; moment about the palm origin] is constant for a given mu
(the corner points and the basis do not move in that frame), so this term is cheap.
"""
from __future__ import annotations

import numpy as np

from escher_core.contact.pyramid import contact_wrench_matrix, pyramid_basis
from escher_core.control.tasks.base import CostTerm, QpLayout


class HandWrenchTask:
    def __init__(self, contact: str, points_local: np.ndarray, weight_force: float, weight_torque: float):
        self.contact = contact
        self.points = np.asarray(points_local, dtype=float)
        self.weight_force, self.weight_torque = float(weight_force), float(weight_torque)
        self.wrench = np.zeros(6)
        self.scale = 0.0       # setpoint weight in [0, 1]; 0 = no setpoint
        self._mu = None
        self._G = None

    def set(self, force, torque=(0.0, 0.0, 0.0), scale: float = 1.0) -> None:
        w = np.concatenate([np.asarray(force, dtype=float).reshape(3), np.asarray(torque, dtype=float).reshape(3)])
        if not np.all(np.isfinite(w)):
            raise ValueError(f"hand wrench setpoint must be finite (N, N m), got {w}")
        if not (0.0 <= scale <= 1.0):
            raise ValueError(f"hand wrench weight must be in [0, 1], got {scale}")
        self.wrench, self.scale = w, float(scale)

    def local_map(self, mu: float) -> np.ndarray:
        """G (6, 16): [force; moment about the palm origin] in the palm frame = G @ rho."""
        if mu != self._mu:
            self._G = contact_wrench_matrix(self.points, pyramid_basis(mu), np.zeros(3))
            self._mu = mu
        return self._G

    def columns(self, layout: QpLayout):
        return layout.rho_cols(self.contact)

    def term(self, layout: QpLayout, mu: float) -> CostTerm | None:
        if self.scale <= 0.0:
            return None
        w = self.scale * np.array([self.weight_force] * 3 + [self.weight_torque] * 3)
        return CostTerm(layout.rho_cols(self.contact), self.local_map(mu), self.wrench, w)


"""The one check of a joint effort command, shared by the simulated world (EscherWorld.step) and the
comms manager (each effort command message): a malformed command raises ValueError saying what is
wrong and what is accepted, before anything changes.

Accepted: one finite effort (N*m) per joint, either as a sequence in `joint_names` order, as a
mapping joint name -> effort, or as a list of names with one effort each; a named command must name
every joint exactly once, in any order.
"""
from __future__ import annotations

from collections import Counter
from collections.abc import Mapping, Sequence

import numpy as np


class EffortCheck:
    """Checks effort commands for the joints `joint_names` (call it; it returns the efforts)."""

    def __init__(self, joint_names: Sequence[str]):
        self.joint_names = list(joint_names)
        self.n = len(self.joint_names)
        self._index = {name: i for i, name in enumerate(self.joint_names)}

    def __call__(self, efforts, names: Sequence[str] | None = None) -> np.ndarray:
        """(n,) float array of the efforts in joint_names order; ValueError if malformed."""
        if isinstance(efforts, Mapping):
            names, efforts = list(efforts), list(efforts.values())
        if names is not None and (names if isinstance(names, list) else list(names)) != self.joint_names:
            return self._reorder(list(names), efforts)
        tau = self._numbers(efforts)
        if tau.shape != (self.n,):
            raise ValueError(f"expected {self.n} efforts (one per joint in joint_names order), "
                             f"got shape {tau.shape}")
        return self._finite(tau)

    def _reorder(self, names: list[str], efforts) -> np.ndarray:
        values = self._numbers(efforts)
        if values.shape != (len(names),):
            raise ValueError(f"{len(names)} joint names but efforts of shape {values.shape}")
        unknown = sorted(set(names) - set(self._index))
        missing = [n for n in self.joint_names if n not in set(names)]
        repeated = sorted(n for n, k in Counter(names).items() if k > 1)
        if unknown or missing or repeated:
            raise ValueError(f"unknown joints {unknown[:3]}, missing joints {missing[:3]}, repeated "
                             f"joints {repeated[:3]} (accepted: each of the {self.n} joints of "
                             "/joint_states exactly once)")
        tau = np.empty(self.n)
        tau[[self._index[n] for n in names]] = values
        return self._finite(tau)

    @staticmethod
    def _numbers(efforts) -> np.ndarray:
        try:
            return np.array(efforts, dtype=float)
        except (TypeError, ValueError) as e:
            raise ValueError(f"efforts are not numbers ({e})") from None

    def _finite(self, tau: np.ndarray) -> np.ndarray:
        if not np.isfinite(tau).all():
            bad = [self.joint_names[i] for i in np.flatnonzero(~np.isfinite(tau))]
            raise ValueError(f"non-finite effort (NaN or infinity) for joints {bad[:3]}")
        return tau

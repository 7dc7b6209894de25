"""Ankle force-torque sensor errors (ATI Mini58-class): start-up offset, drift and noise.

    ft = ForceTorqueErrors(ForceTorqueSpec(...), dt=0.001, rng=rng)
    f_m, t_m = ft.read(f_true, t_true)      # once per sample; N, N m in the sensor frame

Reading = truth + offset_k + white noise, where the offset starts at a draw of N(0, offset_std)
per axis and walks: offset_k+1 = offset_k + N(0, drift * sqrt(dt)) (a strain-gauge sensor's
thermal zero drift). The sign convention of the truth is escher_core.sim.sensors'.
"""
from __future__ import annotations

import numpy as np

from escher_core.sim.hardware.profile import ForceTorqueSpec


class ForceTorqueErrors:
    def __init__(self, spec: ForceTorqueSpec, dt: float, rng: np.random.Generator):
        if not dt > 0:
            raise ValueError(f"F/T sample period must be > 0 s, got {dt}")
        self.spec, self.rng = spec, rng
        s = spec
        self.offset = np.concatenate([rng.normal(0.0, s.offset_force_std, 3),
                                      rng.normal(0.0, s.offset_torque_std, 3)])
        self._walk = np.repeat([s.drift_force, s.drift_torque], 3) * np.sqrt(dt)
        self._noise = np.repeat([s.noise_force_std, s.noise_torque_std], 3)

    def read(self, force, torque) -> tuple[np.ndarray, np.ndarray]:
        """(force N, torque N m): the true wrench with the current offset and a noise sample."""
        w = np.concatenate([np.asarray(force, dtype=float), np.asarray(torque, dtype=float)])
        w = w + self.offset + self.rng.normal(0.0, 1.0, 6) * self._noise
        self.offset = self.offset + self.rng.normal(0.0, 1.0, 6) * self._walk
        return w[:3], w[3:]

"""Joint encoders, joint velocity and measured effort as an ESCHER-class drive reports them.

    enc = JointEncoders(EncoderSpec(), VelocitySpec(), n_joints=38, dt=0.001, rng=rng)
    q_m, qd_m = enc.read(q_true)            # once per sample, rad and rad/s
    tau_m = EffortSensors(EffortSpec(), 38, rng).read(tau_applied)   # N m

Position: the true angle plus the joint's zero offset, plus electrical noise in counts, rounded to
whole counts: q_m = res * round((q + offset) / res + n), n ~ N(0, noise_counts), res = 2 pi / 2^bits.
Velocity: what the drive computes from those counts, the backward difference (q_m,k - q_m,k-1) / dt
through a first-order low-pass (escher_core.friction.filters.LowPass); 0 on the first sample.
"""
from __future__ import annotations

import numpy as np

from escher_core.friction.filters import LowPass
from escher_core.sim.hardware.profile import EffortSpec, EncoderSpec, VelocitySpec


class JointEncoders:
    """Quantised, noisy joint angles and the differentiated, filtered joint velocities."""

    def __init__(self, spec: EncoderSpec | None, velocity: VelocitySpec | None, n_joints: int,
                 dt: float, rng: np.random.Generator):
        """spec None: positions exact; velocity None: the true velocity is passed through."""
        if not dt > 0:
            raise ValueError(f"encoder sample period must be > 0 s, got {dt}")
        self.spec, self.velocity_spec, self.dt, self.rng = spec, velocity, float(dt), rng
        self.n = int(n_joints)
        self.offset = (rng.normal(0.0, spec.offset_std, self.n) if spec is not None and spec.offset_std > 0
                       else np.zeros(self.n))
        self._filter = LowPass(velocity.cutoff_hz, dt) if velocity is not None else None
        self._q_prev: np.ndarray | None = None

    def position(self, q_true: np.ndarray) -> np.ndarray:
        """Measured joint angles (rad) of the true angles `q_true` (rad)."""
        if self.spec is None:
            return np.array(q_true, dtype=float)
        res = self.spec.resolution
        counts = (np.asarray(q_true, dtype=float) + self.offset) / res
        if self.spec.noise_counts > 0:
            counts = counts + self.rng.normal(0.0, self.spec.noise_counts, self.n)
        return res * np.round(counts)

    def read(self, q_true: np.ndarray, qd_true: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(angles rad, velocities rad/s) of one sample; call once per sample period dt."""
        q_m = self.position(q_true)
        if self._filter is None:
            qd_m = np.array(qd_true, dtype=float)
        else:
            diff = np.zeros(self.n) if self._q_prev is None else (q_m - self._q_prev) / self.dt
            qd_m = self._filter(diff).copy()
        self._q_prev = q_m
        return q_m, qd_m


class EffortSensors:
    """Measured joint efforts: the applied effort plus white noise (N m)."""

    def __init__(self, spec: EffortSpec | None, n_joints: int, rng: np.random.Generator):
        self.spec, self.n, self.rng = spec, int(n_joints), rng

    def read(self, tau: np.ndarray) -> np.ndarray:
        tau = np.array(tau, dtype=float)
        if self.spec is None or self.spec.std == 0:
            return tau
        return tau + self.rng.normal(0.0, self.spec.std, self.n)

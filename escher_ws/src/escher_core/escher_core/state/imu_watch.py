"""A stale IMU (issue 18): one that repeats the same reading. A live IMU's noise never repeats a
sample to the last bit, so a reading repeated for longer than `stale_after` is a frozen sensor, or
a silent one whose last message stands in (escher_core.stamps' hold rule). The estimator then runs
on leg odometry (BaseStateEstimator.step(imu_stale=True)) until a new value arrives."""
from __future__ import annotations

import numpy as np


class ImuWatch:
    """Repeated-reading detector; times in s."""

    def __init__(self, stale_after: float):
        if not stale_after > 0:
            raise ValueError(f"stale_after must be > 0 s, got {stale_after!r}")
        self.stale_after = float(stale_after)
        self._values: tuple | None = None
        self.same_since: float | None = None    # s: the reading has repeated since (None: it changes)

    def stale(self, t: float, specific_force, angular_velocity) -> bool:
        """Feed one sample at time t (s); True once its numbers have repeated for more than stale_after."""
        values = tuple(np.concatenate([np.asarray(specific_force, float), np.asarray(angular_velocity, float)]))
        if values != self._values:
            self._values, self.same_since = values, None
            return False
        if self.same_since is None:
            self.same_since = t
        return t - self.same_since > self.stale_after

    def repeated_for(self, t: float) -> float:
        """s the current reading has repeated at time t (0 while it changes)."""
        return 0.0 if self.same_since is None else t - self.same_since

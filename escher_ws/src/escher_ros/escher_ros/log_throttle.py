"""A log throttle on the node's own clock of messages (sim time stamps), for the 1 kHz paths.

rclpy's `throttle_duration_sec` costs about 0.4 ms per call, logged or not (measured 2026-12-25:
431 us): called once per sensor sample it made the state estimator fall behind a free-running
sim, and the held samples that followed each called it again. `LogThrottle.allow` is a dict look-up.

    throttle = LogThrottle(0.5)
    if throttle.allow("imu", stamp_ns):
        node.get_logger().warn("...")
"""
from __future__ import annotations


class LogThrottle:
    def __init__(self, period: float):
        """period: s (of the stamps' clock) between two messages of one key."""
        if not period > 0:
            raise ValueError(f"period must be > 0 s, got {period!r}")
        self.period_ns = int(period * 1e9)
        self.last: dict[str, int] = {}

    def allow(self, key: str, stamp_ns: int) -> bool:
        """True (and remembered) if `key` was not allowed within the last period before `stamp_ns`;
        a stamp that went back (a sim reset) allows at once."""
        last = self.last.get(key)
        if last is not None and 0 <= stamp_ns - last < self.period_ns:
            return False
        self.last[key] = stamp_ns
        return True

"""escher_ros.log_throttle: the sim-time throttle of the nodes' 1 kHz log lines (no DDS needed)."""
from __future__ import annotations

import pytest

from escher_ros.log_throttle import LogThrottle

MS = 1_000_000


def test_one_line_per_key_per_period_of_stamps_and_a_reset_allows_at_once():
    t = LogThrottle(0.5)
    allowed = [k for k in range(0, 1200) if t.allow("imu", k * MS)]
    assert allowed == [0, 500, 1000]
    assert t.allow("joints", 700 * MS)              # keys are independent
    assert t.allow("imu", 10 * MS)                  # the stamps went back (a sim reset)


def test_the_period_must_be_positive():
    with pytest.raises(ValueError, match="period must be > 0 s"):
        LogThrottle(0.0)

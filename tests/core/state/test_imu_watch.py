"""ImuWatch: a reading repeated for longer than stale_after is stale; a new value ends it."""
from __future__ import annotations

import pytest

from escher_core.state.imu_watch import ImuWatch


def test_a_repeated_reading_is_stale_after_stale_after_and_a_new_value_ends_it():
    watch = ImuWatch(0.05)
    f, w = [0.1, 0.0, 9.8], [0.0, 0.01, 0.0]
    assert not watch.stale(0.000, f, w)
    stale = [watch.stale(0.001 * k, f, w) for k in range(1, 80)]
    first = stale.index(True) + 1            # the sample index (ms) that is first stale
    assert 51 <= first <= 53, f"stale from {first} ms"
    assert all(stale[first - 1:])
    assert watch.repeated_for(0.079) == pytest.approx(0.078)
    assert not watch.stale(0.080, [0.1, 0.0, 9.8 + 1e-12], w)     # one bit of noise is a live sensor
    assert watch.repeated_for(0.080) == 0.0


def test_stale_after_must_be_positive():
    with pytest.raises(ValueError, match="stale_after must be > 0 s"):
        ImuWatch(0.0)

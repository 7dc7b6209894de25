"""The comms manager's per-message fault filter, on sim time only."""
import numpy as np
import pytest

from escher_core import topics
from escher_core.faults import SensorFaults, check_fault

FT = topics.LEFT_ANKLE_FT
DT = 0.001


def run(faults, topic, values_at, t0=0.0, t1=1.0):
    """(t, published numbers or None) per tick of 1 ms."""
    out = []
    for k in range(int(round((t1 - t0) / DT))):
        t = t0 + k * DT
        out.append((t, faults.apply(topic, t, values_at(t))))
    return out


def ramp(t):
    return np.array([0.0, 0.0, 400.0 + 100.0 * t, 0.0, 0.0, 0.0])


def test_silent_drops_only_the_target_in_the_window():
    f = SensorFaults()
    f.add(check_fault("silent", FT, 0.2, 0.3))
    got = run(f, FT, ramp)
    dropped = [t for t, v in got if v is None]
    assert min(dropped) == pytest.approx(0.2) and max(dropped) == pytest.approx(0.499)
    assert len(dropped) == 300
    assert f.apply(topics.RIGHT_ANKLE_FT, 0.3, ramp(0.3)) is not None


def test_frozen_repeats_the_last_value_before_the_fault():
    f = SensorFaults()
    f.add(check_fault("frozen", FT, 0.5, 0.2))
    got = dict(run(f, FT, ramp))
    before = ramp(0.499)
    for t, v in got.items():
        if 0.5 <= t < 0.7 - 1e-9:
            np.testing.assert_array_equal(v, before)
        else:
            np.testing.assert_allclose(v, ramp(t))


def test_spike_adds_its_magnitude_to_the_normal_axis():
    f = SensorFaults()
    f.add(check_fault("spike", FT, 0.1, 0.01, magnitude=250.0))
    v = f.apply(FT, 0.105, ramp(0.105))
    assert v[2] == pytest.approx(ramp(0.105)[2] + 250.0) and v[0] == 0.0
    assert f.apply(FT, 0.111, ramp(0.111))[2] == pytest.approx(ramp(0.111)[2])


def test_loss_drops_the_fraction_with_a_seeded_draw():
    def dropped(seed):
        f = SensorFaults()
        f.add(check_fault("loss", "sensors", 0.0, 10.0, fraction=0.1, seed=seed))
        return [v is None for _, v in run(f, topics.IMU, ramp, 0.0, 10.0)]
    a, b, c = dropped(1), dropped(1), dropped(2)
    assert a == b and a != c
    assert 0.09 < np.mean(a) < 0.11   # 10000 draws: sigma 0.3 %


def test_an_ended_fault_is_forgotten_and_a_box_fault_is_not_a_sensor_fault():
    f = SensorFaults()
    f.add(check_fault("silent", FT, 0.0, 0.1))
    f.apply(FT, 0.2, ramp(0.2))
    assert f.faults == []
    with pytest.raises(ValueError, match="not a sensor fault"):
        f.add(check_fault("box_removed", "box", 0.0, 0.0))

"""A fault's validation: every wrong field is refused naming it and what is accepted."""
import pytest

from escher_core import topics
from escher_core.faults import FAULTED_SENSORS, check_fault


def test_a_sensor_fault_is_active_in_its_sim_time_window():
    f = check_fault("silent", topics.LEFT_ANKLE_FT, start=1.0, duration=2.0)
    assert [f.active(t) for t in (0.999, 1.0, 2.999, 3.0)] == [False, True, True, False]
    assert f.topics == (topics.LEFT_ANKLE_FT,)


def test_sensors_targets_every_published_sensor():
    f = check_fault("loss", "sensors", 0.0, 10.0, fraction=0.1, seed=3)
    assert f.topics == FAULTED_SENSORS and len(FAULTED_SENSORS) == 4


def test_box_faults_target_the_box_and_have_no_topics():
    f = check_fault("box_moved", "box", 2.0, 0.0, magnitude=0.3)
    assert f.topics == () and f.magnitude == 0.3


@pytest.mark.parametrize("args,words", [
    (("melt", topics.IMU, 0.0, 1.0), "accepted: silent, frozen, spike, loss, box_moved, box_removed"),
    (("silent", topics.ODOMETRY, 0.0, 1.0), "accepted: joint_states"),
    (("silent", topics.IMU, 0.0, -1.0), "duration"),
    (("silent", topics.IMU, float("nan"), 1.0), "start must be finite"),
    (("spike", topics.JOINT_STATES, 0.0, 1.0, 10.0), "accepted: left_ankle_ft/wrench"),
    (("spike", topics.IMU, 0.0, 1.0, 0.0), "magnitude != 0"),
    (("loss", "sensors", 0.0, 1.0, 0.0, 1.5), "0 < fraction <= 1"),
    (("box_moved", topics.IMU, 0.0, 0.0, 0.2), "targets 'box'"),
    (("box_moved", "box", 0.0, 0.0, 0.0), "0 < |magnitude| <= 1"),
])
def test_a_wrong_field_is_refused_naming_it(args, words):
    with pytest.raises(ValueError, match=words.replace("(", r"\(").replace("|", r"\|")):
        check_fault(*args)

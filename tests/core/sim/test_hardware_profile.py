"""Sensor profiles (config/sensors_<name>.yaml): parsing, validation, the two shipped profiles."""
from __future__ import annotations

import math

import pytest

from escher_core.sim.hardware.profile import (IDEAL, EncoderSpec, available_profiles, load_profile,
                                              parse_profile)


def test_shipped_profiles_ideal_passes_through_and_realistic_models_every_sensor():
    assert {"ideal", "realistic"} <= set(available_profiles())
    assert load_profile("ideal").ideal
    r = load_profile("realistic")
    assert not r.ideal
    for section in ("encoders", "joint_velocity", "effort", "force_torque", "imu", "model_error"):
        assert getattr(r, section) is not None, section
    # 18-bit encoder: one count is 2 pi / 2^18 rad
    assert math.isclose(r.encoders.resolution, 2 * math.pi / 2 ** 18)
    assert r.imu.gyro_bias_std > 0 and r.force_torque.drift_force > 0


def test_a_profile_object_is_returned_as_is():
    assert load_profile(IDEAL) is IDEAL


@pytest.mark.parametrize("data, field", [
    ({"encoders": {"bits": 40}}, "encoders.bits"),
    ({"encoders": {"bits": 17.5}}, "encoders.bits"),
    ({"imu": {"gyro_bias_std": -1.0}}, "imu.gyro_bias_std"),
    ({"force_torque": {"offset": 2.0}}, "force_torque.offset"),
    ({"lidar": {}}, "lidar"),
    ({"effort": {"std": float("nan")}}, "effort.std"),
])
def test_a_bad_field_is_named_with_the_file(data, field):
    with pytest.raises(ValueError, match=rf"my.yaml: field '{field}'"):
        parse_profile(data, "x", "my.yaml")


def test_a_model_error_of_a_quarter_or_more_is_refused():
    with pytest.raises(ValueError, match="mass_std"):
        parse_profile({"model_error": {"mass_std": 0.3}}, "x", "my.yaml")


def test_an_unknown_profile_lists_the_available_ones(tmp_path):
    with pytest.raises(ValueError, match="available: .*realistic"):
        load_profile("noisy_robot")
    bad = tmp_path / "sensors_bad.yaml"
    bad.write_text("encoders: [1, 2\n")
    with pytest.raises(ValueError, match="not valid YAML"):
        load_profile(bad)


def test_defaults_fill_what_a_section_leaves_out():
    p = parse_profile({"encoders": {"bits": 17}}, "x", "my.yaml")
    assert p.encoders == EncoderSpec(bits=17)
    assert p.imu is None and not p.ideal


def test_scenarios_name_their_sensor_profile():
    from escher_core.sim.scenario import load_scenario, parse_scenario
    assert load_scenario("standing").sensors == "realistic"
    assert load_scenario("table").sensors == "realistic"
    # the box scene (demo, end-to-end estimate) stays on ideal until the estimator meets the thesis
    # window on realistic (config/scenario_box.yaml says why)
    assert load_scenario("box").sensors == "ideal"
    assert parse_scenario({}, "x", "s.yaml").sensors == "ideal"
    with pytest.raises(ValueError, match=r"s.yaml: field 'sensors' must be one of .*ideal"):
        parse_scenario({"sensors": "perfect"}, "x", "s.yaml")

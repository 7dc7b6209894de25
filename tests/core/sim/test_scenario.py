"""Scenario files (sim/scenario.py) and the world's own argument checks."""
from __future__ import annotations

import pytest

from escher_core.sim.scenario import load_scenario
from escher_core.sim.world import EscherWorld


def test_scenarios_load_and_bad_files_name_the_problem(tmp_path):
    box = load_scenario("box")
    assert box.box is not None and box.box.mu_s == 0.5 and box.box.mu_k == 0.4
    assert box.box.top_height == pytest.approx(1.2)
    assert load_scenario("standing").box is None
    with pytest.raises(ValueError, match="scenario_nope.yaml"):
        load_scenario("nope")
    bad = tmp_path / "scenario_bad.yaml"
    cases = {
        "box: {size: [1, 1, 1.2], position: [1, 0, 0.6], mu_s: 0.3, mu_k: 0.4}": "box.mu_k",
        "box: {size: [1, -1, 1.2], position: [1, 0, 0.6], mu_s: 0.5, mu_k: 0.4}": "box.size",
        "robot: {base_xy: [0, 0], initial_posture: sitting}": "robot.initial_posture",
        "noise: {seed: -3}": "noise.seed",
        "robot: {base_yaw: .nan}": "robot.base_yaw",
        "colour: red": "colour",
        "- just a list": "<top>",
        "box: [unclosed": "not valid YAML",
    }
    for text, field in cases.items():
        bad.write_text(text + "\n")
        with pytest.raises(ValueError, match="scenario_bad.yaml") as e:
            load_scenario(bad)
        assert field in str(e.value), (text, str(e.value))
    for bad_rate in (-5, 250.0, float("nan")):
        with pytest.raises(ValueError, match="physics_rate"):
            EscherWorld("standing", physics_rate=bad_rate)

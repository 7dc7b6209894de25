"""Parameter definition files (escher_core.params): each node's parameters are declared once, in
config/<node>.yaml, with a default, a description and what is accepted; a value is checked
against it and refused saying what is accepted; the core config objects take their defaults from it."""
from __future__ import annotations

import math
from dataclasses import MISSING, fields

import pytest

from escher_core import paths
from escher_core.friction.config import EstimatorConfig
from escher_core.motion.config import MotionConfig
from escher_core.params import ParameterSchema, schema

NODES = ("comms_manager", "momentum_controller", "motion_manager", "friction_estimator", "bag_recorder", "bag_player")


@pytest.mark.parametrize("node", NODES)
def test_every_parameter_has_a_type_a_description_and_a_default_it_accepts(node):
    s = schema(node)
    assert s.path == paths.config(f"{node}.yaml") and s.specs
    for spec in s.specs.values():
        assert spec.description.strip(), spec.name
        assert spec.check(spec.default) == spec.default
    assert s.specs["use_sim_time"].type == "bool"        # every node says how it keeps time


def test_a_value_is_converted_or_refused_with_what_is_accepted():
    s = schema("motion_manager")
    assert s.check({"update_rate": 100})["update_rate"] == 100.0 and isinstance(s.check({})["update_rate"], float)
    for bad, says in [(-1.0, "> 0.0"), (math.nan, "a finite number"), (True, "a finite number"), ("fast", "a finite number")]:
        with pytest.raises(ValueError, match="parameter update_rate") as err:
            s.check({"update_rate": bad})
        assert says in str(err.value)
    with pytest.raises(ValueError, match=r"in \[0.0, 1.0\]"):
        s.check({"hand_task_weight_free": 1.5})
    with pytest.raises(ValueError, match="unknown motion_manager parameters \\['update_hz'\\]; accepted: use_sim_time"):
        s.check({"update_hz": 100.0})
    with pytest.raises(ValueError, match="one of receive, header"):
        schema("bag_recorder").check({"log_time": "sometimes"})
    assert schema("bag_recorder").check({"topics": ["/a", "/b/*"]})["topics"] == ["/a", "/b/*"]
    with pytest.raises(ValueError, match="a list of strings"):
        schema("bag_recorder").check({"topics": "/a"})
    assert schema("comms_manager").check({"solver_iterations": 200.0})["solver_iterations"] == 200
    with pytest.raises(ValueError, match="an integer"):
        schema("comms_manager").check({"solver_iterations": 2.5})


@pytest.mark.parametrize("text,says", [
    ("n:\n  a:\n    type: float\n    default_value: 1.0\n    description: x\n", "type 'float'"),
    ("n:\n  a:\n    type: double\n    default_value: 1.0\n", "lacks description"),
    ("n:\n  a:\n    type: double\n    default_value: -1.0\n    description: x\n    validation:\n      gt<>: [0.0]\n",
     "default_value of parameter a = -1.0"),
    ("n:\n  a:\n    type: double\n    default_value: 1.0\n    description: x\n    validation:\n      positive<>: []\n",
     "validations ['positive<>']"),
    ("m:\n  a:\n    type: bool\n    default_value: true\n    description: x\n", "node name 'n'"),
])
def test_a_broken_definition_file_is_refused_naming_the_problem(tmp_path, text, says):
    path = tmp_path / "n.yaml"
    path.write_text(text)
    with pytest.raises(ValueError) as err:
        ParameterSchema.from_file(path, "n")
    assert says in str(err.value) and str(path) in str(err.value)


def test_groups_make_dotted_names(tmp_path):
    path = tmp_path / "n.yaml"
    path.write_text("n:\n  friction:\n    right_hand:\n      type: double\n      default_value: 0.2\n"
                    "      description: mu\n      validation:\n        bounds<>: [0.0, 5.0]\n")
    defaults = ParameterSchema.from_file(path, "n").defaults()
    assert defaults == {"friction.right_hand": 0.2}
    assert ParameterSchema.nested(defaults) == {"friction": {"right_hand": 0.2}}


@pytest.mark.parametrize("config,node", [(MotionConfig, "motion_manager"), (EstimatorConfig, "friction_estimator")])
def test_the_core_configs_take_their_defaults_from_the_file(config, node):
    loaded, defaults = config.load(), schema(node).defaults()
    assert {f.name: getattr(loaded, f.name) for f in fields(config)} == {f.name: defaults[f.name] for f in fields(config)}
    assert all(f.default is MISSING and f.default_factory is MISSING for f in fields(config))   # none in Python


def test_the_estimator_request_takes_the_files_defaults():
    c = EstimatorConfig.load(default_step_period=0.5, default_hold_time=2.0)
    r = c.request("right_hand", 15.0, 0.5)                 # 0 / negative / empty select the defaults
    assert (r.step_period, r.hold_time, r.max_tangential_force, r.direction) == (0.5, 2.0, 30.0, "y")
    assert (r.timeout, r.ramp_down_time) == (c.timeout, c.ramp_down_time)
    with pytest.raises(ValueError, match="imu_weight"):
        EstimatorConfig.load(imu_weight=-0.5)               # -1 (measured) or [0, 1]

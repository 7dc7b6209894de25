"""ControllerConfig (config.py): built from the definition file config/momentum_controller.yaml
alone (no parameter written in Python), its groups as attributes, a change checked like a start value."""
import pytest

from escher_core.control import ControllerConfig
from escher_core.model.names import CONTACTS
from escher_core.params import schema


def test_every_parameter_comes_from_the_definition_file():
    cfg, defaults = ControllerConfig.load(), schema("momentum_controller").defaults()
    assert cfg.flat() == {name: value for name, value in defaults.items() if name != "use_sim_time"}
    assert cfg.friction.left_hand == 0.2 and cfg.friction.left_foot == 0.8     # the groups are attributes
    assert cfg.limits.hand_max_force == 150.0 and cfg.qp.max_iter == 4000 and cfg.qp.eps_abs == 1e-5
    assert {name.split(".")[1] for name in defaults if name.startswith("friction.")} == set(CONTACTS)
    assert not hasattr(cfg, "use_sim_time")                                     # rclpy's, not the core's
    again = ControllerConfig.load({"weights.contact": 10, "friction.right_hand": 0.5})
    assert again.weights.contact == 10.0 and isinstance(again.weights.contact, float)
    assert again.friction.right_hand == 0.5 and again.friction.left_hand == 0.2


@pytest.mark.parametrize("name,bad,says", [
    ("friction.right_hand", "abc", "it must be a finite number >= 0.0 and < 10.0"),
    ("friction.right_hand", 10.0, "< 10.0"),
    ("weights.contact", -1.0, "it must be a finite number >= 0.0"),
    ("gains.posture_kp", -0.5, ">= 0.0"),
    ("qp.max_iter", 0, "an integer >= 1"),
    ("posture", "walking", "one of nominal_stance, hand_on_box"),
    ("weights.contacts", 1.0, "unknown momentum_controller parameter"),
])
def test_a_bad_value_is_refused_saying_what_is_accepted_and_changes_nothing(name, bad, says):
    cfg = ControllerConfig.load()
    before = cfg.flat()
    with pytest.raises(ValueError) as err:
        cfg.set(name, bad)
    assert says in str(err.value) and name in str(err.value)
    assert cfg.flat() == before
    with pytest.raises(ValueError) as err:
        ControllerConfig.load({name: bad})
    assert says in str(err.value) or "unknown momentum_controller parameters" in str(err.value)


def test_a_change_is_checked_and_taken():
    cfg = ControllerConfig.load()
    cfg.set("friction.right_hand", 1)
    cfg.set("posture", "hand_on_box")
    assert cfg.friction.right_hand == 1.0 and isinstance(cfg.friction.right_hand, float)
    assert cfg.posture == "hand_on_box" and cfg.flat()["friction.right_hand"] == 1.0
    with pytest.raises(AttributeError, match="set()"):
        cfg.weights.contact = 5.0                  # only through set(), which checks

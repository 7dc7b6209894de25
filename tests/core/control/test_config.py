"""ControllerConfig (config.py): the parameter file and the dotted ROS names."""
import pytest

from escher_core.control import ControllerConfig


def test_config_file_and_dotted_parameters():
    cfg = ControllerConfig.from_yaml()
    flat = cfg.flat()
    assert flat["friction.left_hand"] == 0.2 and flat["friction.left_foot"] == 0.8
    assert flat["limits.hand_max_force"] == 150.0
    assert flat["qp.eps_abs"] == pytest.approx(1e-5)
    again = ControllerConfig.from_flat(flat)
    assert again.flat() == flat

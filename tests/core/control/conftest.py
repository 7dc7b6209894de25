import numpy as np
import pytest

from escher_core.control.config import ControllerConfig
from escher_core.model import RobotModel
from escher_core.model.postures import HAND_ON_BOX
from escher_core.sim.world import EscherWorld


@pytest.fixture(scope="session")
def model():
    return RobotModel()


@pytest.fixture(scope="session")
def box_state():
    """(q, v, t) after 0.3 s of joint hold in the box scene, right palm on the box (HAND_ON_BOX)."""
    with EscherWorld("box") as w:
        w.reset("hand_on_box")
        for _ in range(300):
            w.step(w.joint_hold_efforts(HAND_ON_BOX))
        st = w.state()
        return st.q.copy(), st.v.copy(), st.time


@pytest.fixture
def config():
    return ControllerConfig.load()


@pytest.fixture
def moving_state(model, box_state):
    """The box-scene state with a random velocity (every task term then has all its parts)."""
    q, v, _ = box_state
    rng = np.random.default_rng(4)
    return q.copy(), v + rng.normal(scale=0.3, size=v.shape)

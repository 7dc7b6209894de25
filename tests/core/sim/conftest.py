import pytest

from escher_core.sim.world import EscherWorld


@pytest.fixture
def standing():
    w = EscherWorld("standing")
    yield w
    w.close()

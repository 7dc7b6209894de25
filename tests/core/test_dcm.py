"""escher_core.dcm: the one DCM / VRP / omega of the controller and the motion manager (eq. 3.2-3.5)."""
import math

import numpy as np
import pytest

from escher_core.dcm import MIN_COM_HEIGHT, dcm, omega, vrp


def test_dcm_and_vrp_definitions():
    c, cd, w = np.array([0.1, 0.0, 1.0]), np.array([0.2, -0.1, 0.0]), 3.0
    np.testing.assert_allclose(dcm(c, cd, w), c + cd / w)                          # eq. 3.3
    ldot = np.array([10.0, -5.0, 2.0])
    np.testing.assert_allclose(vrp(c, ldot, 77.0, w, 0.5), c - ldot / (77.0 * (w * w - 0.5)))  # eq. 3.4
    # a CoM 0.9 m above the support moving at 0.3 m/s: x + 0.3 / sqrt(9.81 / 0.9)
    assert dcm((0.0, 0.0, 0.9), (0.3, 0.0, 0.0), omega(0.9))[0] == pytest.approx(0.3 / math.sqrt(9.81 / 0.9))


def test_omega_is_the_pendulum_frequency_and_refuses_a_low_com():
    assert omega(1.0) == pytest.approx(math.sqrt(9.81))
    assert omega(0.5, gravity=1.62) == pytest.approx(math.sqrt(1.62 / 0.5))
    assert omega(MIN_COM_HEIGHT) == pytest.approx(math.sqrt(9.81 / 0.2))
    for bad in (MIN_COM_HEIGHT - 1e-6, 0.0, -0.3, float("nan"), float("inf")):
        with pytest.raises(ValueError, match="CoM height"):
            omega(bad)

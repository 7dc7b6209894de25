"""escher_core.rotations: the one cross product and quaternion conversion of the project."""
import math

import numpy as np
import pinocchio as pin
import pytest

from escher_core.rotations import cross, matrix_to_quat, quat_to_matrix, tilt_angle


def _quats(n, seed=3):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def test_cross_is_the_vector_product():
    rng = np.random.default_rng(1)
    for a, b in rng.normal(size=(200, 2, 3)):
        np.testing.assert_allclose(cross(a, b), np.cross(a, b), rtol=0, atol=1e-15)
    assert np.array_equal(cross([1, 0, 0], [0, 1, 0]), [0, 0, 1])


def test_quat_to_matrix_is_pinocchios_rotation_to_the_bit():
    for x, y, z, w in _quats(2000):
        R = quat_to_matrix([x, y, z, w])
        assert np.array_equal(R, pin.Quaternion(w, x, y, z).toRotationMatrix())
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)


def test_matrix_to_quat_inverts_quat_to_matrix_up_to_sign():
    for q in _quats(2000):
        back = matrix_to_quat(quat_to_matrix(q))
        assert np.linalg.norm(back) == pytest.approx(1.0, abs=1e-12)
        np.testing.assert_allclose(back * np.sign(back @ q), q, atol=1e-9)
    # half turns (w = 0): the sign choice still gives the same rotation
    for q in ([1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0], [0.6, 0.8, 0, 0]):
        np.testing.assert_allclose(quat_to_matrix(matrix_to_quat(quat_to_matrix(q))), quat_to_matrix(q),
                                   atol=1e-12)


def test_tilt_angle_is_the_angle_between_the_z_axes():
    assert tilt_angle((0.0, math.sin(0.15), 0.0, math.cos(0.15))) == pytest.approx(0.3)     # 0.3 rad pitch
    assert tilt_angle((0.0, 0.0, math.sin(0.7), math.cos(0.7))) == pytest.approx(0.0)     # yaw is no tilt
    for q in _quats(200):
        z = quat_to_matrix(q)[:, 2]
        assert tilt_angle(3.0 * q) == pytest.approx(math.acos(np.clip(z[2], -1, 1)), abs=1e-7)   # any norm
    for bad in [(0.0, 0.0, 0.0, 0.0), (math.nan, 0.0, 0.0, 1.0)]:
        with pytest.raises(ValueError, match="finite and non-zero"):
            tilt_angle(bad)

"""escher_core.rotations: the one cross product and quaternion conversion of the project."""
import numpy as np
import pinocchio as pin
import pytest

from escher_core.rotations import cross, matrix_to_quat, quat_to_matrix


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

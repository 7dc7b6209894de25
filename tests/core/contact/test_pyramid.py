"""Inner friction pyramid (thesis eq. 3.7-3.8): escher_core.contact.pyramid."""
import numpy as np
import pytest

from escher_core.contact import pyramid as pyr


@pytest.mark.parametrize("mu", [0.0, 0.2, 0.5, 0.8, 1.5])
def test_basis_vectors_are_unit_and_lie_on_the_cone(mu):
    B = pyr.pyramid_basis(mu)
    assert B.shape == (3, 4)
    np.testing.assert_allclose(np.linalg.norm(B, axis=0), 1.0, atol=1e-12)
    np.testing.assert_allclose(np.hypot(B[0], B[1]), mu * B[2], atol=1e-12)
    assert np.all(B[2] > 0)
    # the four directions are the diagonals (+,+), (-,+), (-,-), (+,-)
    np.testing.assert_allclose(np.sign(B[:2]).T, [[1, 1], [-1, 1], [-1, -1], [1, -1]] if mu > 0 else np.zeros((4, 2)))


def test_any_nonnegative_rho_gives_a_force_inside_the_cone():
    rng = np.random.default_rng(3)
    for mu in (0.2, 0.5, 1.0):
        B = pyr.pyramid_basis(mu)
        rho = rng.exponential(10.0, size=(1000, 4))
        f = rho @ B.T
        assert np.all(np.hypot(f[:, 0], f[:, 1]) <= mu * f[:, 2] + 1e-9)
        # inscribed: along x the largest ratio is mu / sqrt(2), from the (+,+) and (+,-) vectors
        fx = np.array([1.0, 0.0, 0.0, 1.0]) @ B.T
        assert fx[1] == pytest.approx(0.0, abs=1e-12)
        assert fx[0] / fx[2] == pytest.approx(mu / np.sqrt(2.0))


def test_wrench_matrix_matches_explicit_sum_of_point_forces():
    rng = np.random.default_rng(4)
    R = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    R *= np.sign(np.linalg.det(R))
    Bw = pyr.world_basis(R, 0.6)
    pts = rng.normal(size=(4, 3))
    ref = rng.normal(size=3)
    rho = rng.exponential(5.0, size=16)
    G = pyr.contact_wrench_matrix(pts, Bw, ref)
    f = pyr.point_forces(rho, Bw)
    np.testing.assert_allclose(G[:3] @ rho, f.sum(0), atol=1e-12)
    np.testing.assert_allclose(G[3:] @ rho, np.cross(pts - ref, f).sum(0), atol=1e-12)
    np.testing.assert_allclose(pyr.rho_to_wrench(rho, pts, Bw, ref), G @ rho)


@pytest.mark.parametrize("bad", [-0.1, float("nan"), float("inf")])
def test_bad_mu_is_rejected_with_a_clear_error(bad):
    with pytest.raises(ValueError, match="mu"):
        pyr.pyramid_basis(bad)


def test_bad_shapes_are_rejected():
    with pytest.raises(ValueError, match="rotation"):
        pyr.world_basis(np.eye(2), 0.5)
    with pytest.raises(ValueError, match="4 entries per point"):
        pyr.point_forces(np.ones(5), pyr.pyramid_basis(0.5))
    with pytest.raises(ValueError, match="points"):
        pyr.contact_wrench_matrix(np.ones((4, 2)), pyr.pyramid_basis(0.5), np.zeros(3))

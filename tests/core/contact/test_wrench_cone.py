"""Contact wrench cone (escher_core.contact.wrench_cone): the face form of the inner pyramids of a
rectangular contact's corners (thesis eq. 3.8) is the same set as {G rho : rho >= 0}."""
import numpy as np
import pytest
from scipy.optimize import nnls

from escher_core.contact import pyramid as pyr
from escher_core.contact.wrench_cone import N_FACES, rectangle, wrench_cone_faces

SOLE = np.array([[0.11, 0.06, 0.0], [-0.11, 0.06, 0.0], [-0.11, -0.06, 0.0], [0.11, -0.06, 0.0]])
# a rectangle off the frame origin (the moments are about the origin, not the centre)
OFF_CENTRE = SOLE * [0.5, 0.8, 1.0] + [0.03, -0.02, 0.0]


def _generators(points, mu):
    return pyr.contact_wrench_matrix(points, pyr.pyramid_basis(mu), np.zeros(3))


@pytest.mark.parametrize("points", [SOLE, OFF_CENTRE], ids=["sole", "off_centre"])
@pytest.mark.parametrize("mu", [0.2, 0.5, 1.2])
def test_faces_hold_every_generated_wrench_and_each_is_a_facet(points, mu):
    H = wrench_cone_faces(points, mu)
    G = _generators(points, mu)
    assert H.shape == (N_FACES, 6)
    assert np.max(H @ G) < 1e-12                      # every generator inside
    rng = np.random.default_rng(1)
    W = G @ rng.exponential(20.0, size=(16, 2000))
    assert np.max(H @ W) < 1e-9                       # so every rho >= 0 combination
    for row in H:                                      # a facet: 5 independent generators on it
        on = np.abs(row @ G) < 1e-12
        assert np.linalg.matrix_rank(G[:, on], tol=1e-9) == 5


@pytest.mark.parametrize("points", [SOLE, OFF_CENTRE], ids=["sole", "off_centre"])
@pytest.mark.parametrize("mu", [0.0, 0.3, 0.9])
def test_a_wrench_inside_the_faces_is_generated_and_one_outside_is_not(points, mu):
    """Both directions of the set equality, by non-negative least squares on G: from a generated
    wrench along a random direction to where the ray leaves the faces, then halfway and 1.5 times
    that far (mu 0: the cone has no f_x, f_y, m_z; the directions stay in it)."""
    H = wrench_cone_faces(points, mu)
    G = _generators(points, mu)
    rng = np.random.default_rng(7)
    for _ in range(200):
        w0 = G @ rng.exponential(10.0, size=16)
        d = rng.normal(size=6) * [10.0, 10.0, 10.0, 1.0, 1.0, 1.0]
        if mu == 0.0:
            d[[0, 1, 5]] = 0.0
        if not np.any(H @ d > 1e-12):       # a ray that never leaves the cone: go the other way
            d = -d
        rate = H @ d
        leaving = rate > 1e-12
        t_exit = np.min(-(H @ w0)[leaving] / rate[leaving])
        assert t_exit > 0.0
        assert nnls(G, w0 + 0.5 * t_exit * d)[1] < 1e-7 * np.linalg.norm(w0)
        outside = w0 + 1.5 * t_exit * d
        assert np.max(H @ outside) > 0.0
        assert nnls(G, outside)[1] > 1e-6 * np.linalg.norm(w0), "a wrench outside a face is generated"


def test_the_normal_force_bound_is_the_sum_of_rho():
    """sum(rho) = sqrt(1 + mu^2) f_z for every rho: a bound on sum(rho) is one on f_z."""
    mu = 0.6
    G = _generators(SOLE, mu)
    rho = np.random.default_rng(3).exponential(5.0, size=16)
    assert rho.sum() == pytest.approx(np.sqrt(1 + mu * mu) * (G @ rho)[2], rel=1e-12)


@pytest.mark.parametrize("points, word", [
    (SOLE[:3], "4 corner points"),
    (SOLE + [0, 0, 0.01], "rectangle"),
    (np.array([[0.1, 0.0, 0], [0.0, 0.1, 0], [-0.1, 0.0, 0], [0.0, -0.1, 0]]), "rectangle"),   # a diamond
])
def test_points_that_are_not_an_axis_aligned_rectangle_are_refused(points, word):
    with pytest.raises(ValueError, match=word):
        rectangle(points)


def test_bad_mu_is_refused():
    with pytest.raises(ValueError, match="mu"):
        wrench_cone_faces(SOLE, -0.1)

"""The exact support region (escher_core.support) against a brute force and static feasibility,
on configurations built here (seeded), not the thesis's."""
import numpy as np
import pytest
from tests.core.support.support_bruteforce import feasible_at, support_points

from escher_core.support import SupportContact, support_region
from escher_core.support.polygon import convex_hull, polygon_area

MASS = 77.0


def random_stance(seed: int) -> list[SupportContact]:
    """Two soles (random place, yaw, size, slight tilt) and one or two hands on random surfaces
    (normal within 70 deg of horizontal, facing the robot), some as points."""
    rng = np.random.default_rng(seed)
    cs = []
    for name, y in (("left_foot", 0.1), ("right_foot", -0.1)):
        cs.append(SupportContact.from_rpy(
            name, [rng.uniform(-0.1, 0.1), y + rng.uniform(-0.05, 0.1) * np.sign(y), 0.0],
            [rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.6, 0.6)],
            [rng.uniform(0.06, 0.14), rng.uniform(0.03, 0.08)], rng.uniform(0.4, 1.0)))
    for k in range(1 + seed % 2):
        side = 1.0 if k == 0 else -1.0
        pos = [rng.uniform(0.2, 0.6), side * rng.uniform(0.2, 0.5), rng.uniform(0.6, 1.4)]
        # frame: z (normal) points from the surface towards the robot, elevation in [-20, 70] deg
        az = np.arctan2(-pos[1], -pos[0]) + rng.uniform(-0.4, 0.4)
        el = rng.uniform(-0.35, 1.2)
        normal = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
        x = np.cross([0.0, 0.0, 1.0], normal)
        x /= np.linalg.norm(x)
        rot = np.column_stack([x, np.cross(normal, x), normal])
        half = (0.0, 0.0) if seed % 3 == 0 else (0.04, 0.04)
        cs.append(SupportContact(f"{'left' if side > 0 else 'right'}_hand", pos, rot, half,
                                 rng.uniform(0.1, 1.0), rng.uniform(40.0, 250.0)))
    return cs


@pytest.mark.parametrize("pyramid", ["inner", "outer"])
@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_area_matches_brute_force_and_vertices_are_feasible(seed, pyramid):
    contacts = random_stance(seed)
    region = support_region(contacts, MASS, pyramid)
    assert region.status == "ok"
    dirs, pts = support_points(contacts, MASS, pyramid)
    brute = polygon_area(convex_hull(pts))
    assert brute > 0.01
    assert region.area_m2 == pytest.approx(brute, rel=0.01)
    # the stated bound holds: the brute force's inner polygon is within [area, outer_area]
    assert brute <= region.outer_area_m2 * (1 + 1e-6)
    assert region.outer_area_m2 <= region.area_m2 * (1 + region.rel_tol) + 1e-12
    # every vertex statically feasible (forces found by the independent LP)
    for v in region.vertices:
        assert feasible_at(contacts, MASS, v, pyramid), f"vertex {v} is not statically feasible"
    # and the brute force's support values never exceed the region's support function by more
    # than the area tolerance allows (no direction where the exact region falls short)
    h_exact = (dirs @ region.vertices.T).max(axis=1)
    h_brute = (dirs * pts).sum(axis=1)
    assert np.all(h_brute - h_exact < 0.01)


def test_vertices_counter_clockwise_and_convex():
    region = support_region(random_stance(5), MASS)
    v = region.vertices
    assert polygon_area(v) > 0
    e = np.roll(v, -1, axis=0) - v
    cross = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
    assert np.all(cross > -1e-9)


def test_a_point_just_outside_is_infeasible():
    contacts = random_stance(2)
    region = support_region(contacts, MASS)
    centre = region.vertices.mean(axis=0)
    for v in region.vertices[::3]:
        out = v + 0.02 * (v - centre) / np.linalg.norm(v - centre)
        assert not feasible_at(contacts, MASS, out)


def test_forces_at_the_vertices_balance_gravity():
    from escher_core.contact.pyramid import contact_wrench_matrix, world_basis
    from escher_core.support.equilibrium import EquilibriumLP
    contacts = random_stance(3)
    lp = EquilibriumLP(contacts, MASS)
    region = support_region(contacts, MASS)
    for v in region.vertices:
        rho = lp.forces_at(v)
        assert rho is not None and np.all(rho >= -1e-9)
        g = np.hstack([contact_wrench_matrix(c.points(), world_basis(c.rotation, c.mu), np.zeros(3))
                       for c in contacts])
        wrench = g @ rho
        w = MASS * 9.81
        # contact wrench = minus gravity's: force (0, 0, w), moment c x (0, 0, w)
        assert wrench == pytest.approx([0, 0, w, v[1] * w, -v[0] * w, 0], abs=1e-4)
    assert lp.forces_at(region.vertices.mean(axis=0) + [5.0, 0.0]) is None

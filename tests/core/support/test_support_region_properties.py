"""Properties of the exact support region: monotone in mu and in the hand's force limit, feet only
= the feet's support polygon, empty when no static equilibrium exists, clear errors."""
import math

import numpy as np
import pytest

from escher_core.support import SupportContact, support_region
from escher_core.support.body import escher_body
from escher_core.support.contacts import normal_only
from escher_core.support.polygon import convex_hull, polygon_area, signed_distance

MASS = 77.0


def feet(yaw_l=0.0, yaw_r=0.0, dx=0.0, mu=0.7):
    return [SupportContact.from_rpy("left_foot", [0.05 + dx, 0.13, 0], [0, 0, yaw_l], [0.12, 0.05], mu),
            SupportContact.from_rpy("right_foot", [-0.03, -0.11, 0], [0, 0, yaw_r], [0.10, 0.06], mu)]


def rail_hand(mu, force):
    """A right palm on a surface whose normal points to the robot (+y) and 30 deg up."""
    return SupportContact.from_rpy("right_hand", [0.45, -0.35, 1.0], [-np.pi / 3, 0.0, 0.3],
                                   [0.04, 0.04], mu, force)


def test_area_grows_monotonically_with_mu():
    areas = [support_region(feet() + [rail_hand(mu, 120.0)], MASS).area_m2
             for mu in np.linspace(0.0, 1.2, 9)]
    rel = 1e-3   # each area is within the region's tolerance
    assert all(b >= a * (1 - 2 * rel) for a, b in zip(areas, areas[1:])), areas
    assert areas[-1] > 1.2 * areas[0]


def test_area_grows_monotonically_with_the_hand_force_limit():
    limits = [10.0, 40.0, 80.0, 150.0, 300.0]
    areas = [support_region(feet() + [rail_hand(0.5, f)], MASS).area_m2 for f in limits]
    assert all(b >= a * (1 - 2e-3) for a, b in zip(areas, areas[1:])), areas
    assert areas[-1] > 1.2 * areas[0]
    unlimited = support_region(feet() + [rail_hand(0.5, None)], MASS)
    assert unlimited.status == "ok" and unlimited.area_m2 >= areas[-1] * (1 - 2e-3)


def test_normal_only_region_lies_inside_the_full_region():
    cs = feet() + [rail_hand(0.6, 150.0)]
    full = support_region(cs, MASS)
    normal = support_region(normal_only(cs), MASS)
    assert normal.area_m2 < full.area_m2
    assert all(signed_distance(v, full.vertices) > -1e-3 for v in normal.vertices)


@pytest.mark.parametrize("yaws", [(0.0, 0.0), (0.3, -0.2), (-0.5, 0.4)])
@pytest.mark.parametrize("pyramid", ["inner", "outer"])
def test_feet_only_equals_their_support_polygon(yaws, pyramid):
    cs = feet(*yaws, dx=0.04)
    region = support_region(cs, MASS, pyramid)
    polygon = convex_hull(np.vstack([c.points()[:, :2] for c in cs]))
    assert region.area_m2 == pytest.approx(polygon_area(polygon), rel=0.01)
    assert all(signed_distance(v, polygon) > -1e-6 for v in region.vertices)


def test_point_contacts_and_a_single_foot():
    one = support_region(feet()[:1], MASS)
    assert one.area_m2 == pytest.approx(0.24 * 0.10, rel=0.01)
    points = [SupportContact.from_rpy(f"p{i}", p, [0, 0, 0], [0, 0], 0.5)
              for i, p in enumerate([[0, 0, 0], [0.3, 0, 0], [0, 0.2, 0]])]
    tri = support_region(points, MASS)
    assert tri.area_m2 == pytest.approx(0.5 * 0.3 * 0.2, rel=0.01)
    single = support_region(points[:1], MASS)
    assert single.status == "ok" and single.area_m2 == 0.0
    assert np.allclose(single.vertices, [[0.0, 0.0]], atol=1e-6)


def test_no_static_equilibrium_gives_an_empty_region():
    wall = SupportContact.from_rpy("left_hand", [0.3, 0.4, 1.2], [np.pi / 2, 0, 0], [0.04, 0.04], 0.0)
    region = support_region([wall], MASS)
    assert region.status == "infeasible" and region.area_m2 == 0.0 and len(region.vertices) == 0
    assert "no static equilibrium" in region.message
    weak = [c.replace(max_normal_force=300.0) for c in feet()]     # 600 N < 755 N of weight
    assert support_region(weak, MASS).status == "infeasible"


def test_opposing_walls_with_unlimited_force_are_unbounded():
    walls = [SupportContact.from_rpy("left_hand", [0.0, 0.3, 1.0], [np.pi / 2, 0, 0], [0.05, 0.05], 0.8),
             SupportContact.from_rpy("right_hand", [0.0, -0.3, 1.0], [-np.pi / 2, 0, 0], [0.05, 0.05], 0.8)]
    region = support_region(walls, MASS)
    assert region.status == "unbounded" and region.summary()["area_m2"] is None


@pytest.mark.parametrize("kwargs, match", [
    (dict(mu=-0.1), "mu must be a finite number >= 0"),
    (dict(mu=float("inf")), "mu must be a finite number >= 0"),
    (dict(max_normal_force=0.0), "max_normal_force must be a finite number > 0"),
    (dict(half_extents=[0.1, -0.1]), "half_extents must be >= 0"),
    (dict(position=[0.0, 1.0]), "position must be 3 finite numbers"),
    (dict(rotation=np.diag([1.0, 1.0, -1.0])), "proper"),
    (dict(name=""), "non-empty string"),
])
def test_bad_contacts_are_refused(kwargs, match):
    args = dict(name="left_foot", position=[0, 0, 0], rotation=np.eye(3), half_extents=[0.1, 0.05],
                mu=0.5, max_normal_force=None)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        SupportContact(**args)


def test_bad_sets_mass_and_pyramid_are_refused():
    with pytest.raises(ValueError, match="at least one contact"):
        support_region([], MASS)
    with pytest.raises(ValueError, match="unique"):
        support_region(feet()[:1] * 2, MASS)
    with pytest.raises(ValueError, match="mass must be"):
        support_region(feet(), -1.0)
    with pytest.raises(ValueError, match="unknown friction pyramid"):
        support_region(feet(), MASS, "cone")


def test_clip_halfplane_and_minkowski_sum():
    from escher_core.support.polygon import clip_halfplane, minkowski_sum
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    assert polygon_area(clip_halfplane(square, (1.0, 0.0), 0.3)) == pytest.approx(0.7)
    assert polygon_area(clip_halfplane(square, (1.0, 1.0), 1.0)) == pytest.approx(0.5)
    assert len(clip_halfplane(square, (1.0, 0.0), 2.0)) == 0
    # square + segment of length 0.5 along x: area 1.5
    assert polygon_area(minkowski_sum(square, [[0, 0], [0.5, 0]])) == pytest.approx(1.5)


def test_a_recorded_standing_state_where_the_warm_started_simplex_stalls():
    # the soles of the demo's robot at t = 12.92 s (joint states + odometry of a recording): the
    # warm-started primal simplex returned "Unknown" on a direction along the soles' long edges;
    # a cold restart of that LP solves it
    left = ([0.02998700074858236, 0.1000096990834502, -7.94647224575118e-06],
            [[0.9999999999787085, -6.5255705486595966e-06, -8.309688935841714e-09],
             [6.525570548874702e-06, 0.999999999978708, 2.5827025016030014e-08],
             [8.309520349580879e-09, -2.5827079240883788e-08, 0.9999999999999996]])
    right = ([0.029988056012420734, -0.09999003254486485, -7.945358098157551e-06],
             [[0.999999999984531, -5.56217757092817e-06, -9.075603522207661e-09],
              [5.562177571030334e-06, 0.9999999999845312, 1.1226044738764374e-08],
              [9.075540929881498e-09, -1.122609521661544e-08, 0.9999999999999997]])
    contacts = [SupportContact(name, p, r, (0.11, 0.06), 0.8, 2000.0 / math.sqrt(1.64))
                for name, (p, r) in (("left_foot", left), ("right_foot", right))]
    region = support_region(contacts, escher_body().mass)      # the URDF's 77 kg, to the last bit
    assert region.status == "ok" and region.area_m2 == pytest.approx(0.22 * 0.32, rel=1e-3)

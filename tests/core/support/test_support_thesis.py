"""The thesis's construction (eq. 5.8, 5.9) against the formulas, and the cases' ESCHER geometry."""
import math

import numpy as np
import pytest

from escher_core.model import RobotModel
from escher_core.support.cases import escher_geometry, escher_mass, feet_contacts, wall_hand
from escher_core.support.polygon import polygon_area
from escher_core.support.thesis import thesis_region


def test_cases_use_escher_geometry_from_the_urdf():
    model = RobotModel()
    g = escher_geometry()
    assert escher_mass() == pytest.approx(model.mass)
    corners = model.contacts["left_foot"].points
    assert 2 * g["foot_half_extents"][0] == pytest.approx(np.ptp(corners[:, 0]))
    feet = feet_contacts()
    assert max(c.points()[:, 0].max() for c in feet) == pytest.approx(0.0)   # toes on r_B


@pytest.mark.parametrize("mu", [0.2, 0.481, 0.5])
def test_eq_5_9_and_the_minkowski_area(mu):
    feet, hand = feet_contacts(), wall_hand(mu)
    t = thesis_region(feet, hand, escher_mass())
    w = escher_mass() * 9.81
    x_e, z_e = 0.4, 1.2                               # r_E relative to r_B = 0
    theta = math.atan2(z_e, x_e)
    assert t.theta == pytest.approx(theta)
    assert t.x_c == pytest.approx(mu * 150.0 * (x_e * math.cos(theta) + z_e * math.sin(theta)) / w)
    assert t.s_n == pytest.approx(150.0 * z_e / w)
    # P (L x W rectangle) + the triangle of shifts (0,0), (0,s_n), (x_c,s_n)
    xs = np.concatenate([c.points()[:, 0] for c in feet])
    ys = np.concatenate([c.points()[:, 1] for c in feet])
    L, W = np.ptp(xs), np.ptp(ys)
    assert polygon_area(t.full) == pytest.approx(L * W + L * t.s_n + W * t.x_c + t.x_c * t.s_n / 2)
    assert polygon_area(t.normal_only) == pytest.approx(L * (W + t.s_n))


def test_construction_refuses_what_it_cannot_do():
    with pytest.raises(ValueError, match="normal force"):
        thesis_region(feet_contacts(), wall_hand(0.5, None), escher_mass())
    top = wall_hand(0.5).replace(rotation=np.eye(3))
    with pytest.raises(ValueError, match="vertical surface"):
        thesis_region(feet_contacts(), top, escher_mass())


def test_the_example_contacts_file_is_the_fig_5_14_b_stance():
    from escher_core import paths
    from escher_core.support import support_region
    from escher_core.support.cases import fig_5_14_contacts
    from escher_core.support.spec import dump_contacts, load_contacts, parse_contacts
    mass, contacts = load_contacts(paths.config("support_region_fig_5_14.yaml"))
    expected = support_region(fig_5_14_contacts(0.5), escher_mass())
    assert support_region(contacts, mass).area_m2 == pytest.approx(expected.area_m2, rel=2e-3)
    # dump -> parse keeps the region
    again = parse_contacts(dump_contacts(mass, contacts))
    assert support_region(again[1], again[0]).area_m2 == pytest.approx(expected.area_m2, rel=2e-3)

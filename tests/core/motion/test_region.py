"""The motion manager's support region (escher_core.motion.region): the static-equilibrium CoM
region of the contacts holding the robot, with the controller's friction and limits, recomputed
only on a change and at most support_region_rate per s; the CoM report and the stable-stand check
against it (issue 14, "Live")."""
from __future__ import annotations

import math

import numpy as np
import pytest

from escher_core.motion import MotionCode
from escher_core.motion.region import SupportTracker, controller_defaults, support_contacts
from escher_core.support import SupportContact, support_region
from escher_core.support.body import escher_body
from escher_core.support.polygon import polygon_area
from tests.core.motion.support import FRAMES, drive, inputs, new_manager, ok

FEET = {"left_foot": (None, None), "right_foot": (None, None)}   # (own normal-force limit, own mu)


def tracker(**controller) -> SupportTracker:
    values = controller_defaults()
    values.update({k.replace("__", "."): v for k, v in controller.items()})
    return SupportTracker(controller=values)


def computed(tr: SupportTracker, support: dict, fr=FRAMES, t: float = 0.0) -> SupportTracker:
    assert tr.update(t, support, fr)
    return tr


def test_two_feet_give_their_support_polygon_and_one_foot_its_sole():
    tr = computed(tracker(), FEET)
    assert tr.region.area_m2 == pytest.approx(0.22 * 0.32, rel=0.01)
    assert tr.distance((0.03, 0.0)) == pytest.approx(0.11, abs=1e-3)        # to the toes and heels
    assert tr.distance((0.19, 0.0)) == pytest.approx(-0.05, abs=1e-3)
    one = computed(tracker(), {"left_foot": (None, None)})                           # single support
    assert one.region.area_m2 == pytest.approx(0.22 * 0.12, rel=0.01)
    assert one.distance((0.03, 0.10)) == pytest.approx(0.06, abs=1e-3)
    assert one.distance((0.03, 0.0)) == pytest.approx(-0.04, abs=1e-3)       # the other sole's side


def test_the_hand_widens_the_region_with_its_friction_and_force_limit():
    hand15 = {**FEET, "right_hand": (15.0, None)}
    feet = computed(tracker(), FEET).region.area_m2
    a = {mu: computed(tracker(friction__right_hand=mu), hand15).region.area_m2 for mu in (0.0, 0.2, 0.5)}
    assert feet * 1.01 < a[0.0] < a[0.2] < a[0.5]
    assert a[0.5] < feet * 1.15                                  # a 15 N hand adds little
    a50 = computed(tracker(), {**FEET, "right_hand": (50.0, None)}).region.area_m2
    assert a50 > a[0.2] * 1.05
    # the controller's cap on sum(rho), 20 N at mu 0.2, is a normal force of 20 / sqrt(1.04) N
    capped = computed(tracker(limits__hand_max_force=20.0), {**FEET, "right_hand": (50.0, None)}).region
    body, mu = escher_body(), controller_defaults()
    direct = support_region([SupportContact(c, p, r, body.half_extents[c], mu[f"friction.{c}"],
                                            20.0 / math.sqrt(1.04) if c == "right_hand" else
                                            mu["limits.foot_max_force"] / math.sqrt(1 + mu[f"friction.{c}"] ** 2))
                             for c, (p, r) in FRAMES.items() if c != "left_hand"], body.mass)
    assert capped.area_m2 == pytest.approx(direct.area_m2, rel=1e-3)
    assert a[0.2] < capped.area_m2 < a50


def test_recomputed_only_on_a_change_and_at_most_at_the_rate():
    tr = computed(tracker(), {**FEET, "right_hand": (15.0, None)})
    v, area = tr.version, tr.region.area_m2
    assert not tr.due(0.019) and tr.due(0.020)                   # 50 Hz
    assert not tr.update(0.02, {**FEET, "right_hand": (15.0, None)}, FRAMES)
    assert tr.set_controller_parameter("friction.left_hand", 0.9)           # not a support contact
    assert not tr.update(0.04, {**FEET, "right_hand": (15.0, None)}, FRAMES)
    assert tr.set_controller_parameter("friction.right_hand", 0.5)          # what the estimator writes
    assert tr.update(0.06, {**FEET, "right_hand": (15.0, None)}, FRAMES) and tr.version == v + 1
    assert tr.region.area_m2 > area * 1.01 and tr.t == 0.06
    # a frame that moved less than the tolerance (5 mm) changes nothing; 2 cm moves the region
    d0 = tr.distance((0.03, 0.0))
    assert not tr.update(0.08, {**FEET, "right_hand": (15.0, None)}, {c: (p + 0.002, r) for c, (p, r) in FRAMES.items()})
    shifted = {c: (p + np.array([0.02, 0.0, 0.0]), r) for c, (p, r) in FRAMES.items()}
    assert tr.update(0.10, {**FEET, "right_hand": (15.0, None)}, shifted)
    assert tr.distance((0.05, 0.0)) == pytest.approx(d0, abs=1e-4)
    # one foot lifted: a new region at the next check
    assert tr.update(0.12, {"left_foot": (None, None)}, shifted) and tr.region.area_m2 == pytest.approx(0.0264, rel=0.01)
    assert tr.due(0.05)                                          # sim time went back: a check is due


def test_bad_controller_values_are_refused_and_change_nothing():
    tr = tracker()
    before = (dict(tr.mu), dict(tr.max_force))
    for name, value in [("friction.right_hand", -0.1), ("friction.right_hand", math.nan), ("friction.left_foot", True),
                        ("limits.hand_max_force", 0.0), ("limits.foot_max_force", "a lot")]:
        with pytest.raises(ValueError, match=name.replace(".", r"\.")):
            tr.set_controller_parameter(name, value)
    assert not tr.set_controller_parameter("weights.contact", 5.0)          # not the region's
    assert not tr.set_controller_parameter("friction.left_knee", 0.5)
    assert (tr.mu, tr.max_force) == before


def test_no_static_equilibrium_no_contacts_and_no_frames():
    tr = computed(tracker(), {"right_hand": (15.0, None)})             # a palm alone cannot hold 77 kg
    assert tr.region.status == "infeasible" and tr.distance((0.45, -0.25)) == -math.inf
    assert computed(tracker(), {}).distance((0.0, 0.0)) == -math.inf
    tr = tracker()
    assert not tr.update(0.0, FEET, None) and tr.distance((0.03, 0.0)) is None
    assert not tr.update(0.1, FEET, {"left_foot": FRAMES["left_foot"]}) and tr.region is None


def test_the_support_contacts_follow_the_behavior_and_the_hand_loads():
    mm, clock = drive("stand_prep")
    assert support_contacts(mm.output()) == FEET                 # joint hold: the feet hold the robot
    mm, clock = drive("multi_contact")
    clock.run(0.1)
    assert support_contacts(mm.output()) == {**FEET, "right_hand": (15.0, None)}
    area = mm.support.region.area_m2
    ok(mm.suspend_slip_safeguard(True, by="a friction probe"))   # the hand is slid on purpose: no friction
    clock.run(0.03)
    assert support_contacts(mm.output())["right_hand"] == (15.0, 0.0)
    assert mm.support.region.area_m2 == pytest.approx(
        computed(tracker(friction__right_hand=0.0), {**FEET, "right_hand": (15.0, None)}).region.area_m2, rel=1e-3)
    assert mm.support.region.area_m2 < area
    ok(mm.suspend_slip_safeguard(False))
    ok(mm.set_contact("right_hand", True, 40.0))              # a new target is a new limit
    clock.run(0.03)
    assert mm.support.region.area_m2 > area * 1.05
    ok(mm.request_behavior("stand_manipulate"))               # deloading: the hand no longer counts
    clock.run(0.03)
    assert support_contacts(mm.output()) == FEET
    assert polygon_area(mm.support.region.vertices) == pytest.approx(0.0704, rel=0.01)
    mm, clock = drive("fall")
    assert support_contacts(mm.output()) == {}


def test_a_com_outside_the_region_is_reported_on_the_tick_it_is_seen():
    mm, clock = drive("stand")
    outs = clock.run(0.01, inputs(dcm=(0.03, 0.0), com=(0.145, 0.0)))        # 5 mm out: within the 1 cm margin
    assert not [e for o in outs for e in o.events if e.code == MotionCode.COM_OUTSIDE_SUPPORT]
    outs = clock.run(0.01, inputs(dcm=(0.03, 0.0), com=(0.16, 0.0)))
    first = outs[0].events
    assert [e.code for e in first] == [MotionCode.COM_OUTSIDE_SUPPORT] and "0.020 m outside" in first[0].message
    assert outs[-1].code == MotionCode.COM_OUTSIDE_SUPPORT and outs[-1].behavior == "stand"   # the DCM is inside
    assert sum(1 for o in outs for e in o.events) == 1          # once per excursion
    outs = clock.run(0.01)
    assert [e.code for e in outs[0].events] == [MotionCode.COM_INSIDE_SUPPORT]


def test_the_stable_stand_needs_the_com_inside_too():
    mm, clock = new_manager()
    clock.run(0.05, inputs(dcm=(0.03, 0.0), com=(0.135, 0.0)))               # 5 mm inside: below 1 cm
    reply = mm.request_behavior("stand")
    assert reply.code == MotionCode.NOT_STABLE and "CoM is +0.005 m" in reply.message
    clock.run(0.05)
    ok(mm.request_behavior("stand"))


def test_a_widened_hand_cone_reaches_the_manager_within_one_check():
    mm, clock = drive("multi_contact")
    clock.run(0.1)
    v, area = mm.support.version, mm.support.region.area_m2
    assert mm.support.set_controller_parameter("friction.right_hand", 0.481)
    clock.run(1.0 / mm.config.support_region_rate)
    assert mm.support.version == v + 1 and mm.support.region.area_m2 > area * 1.01
    clock.run(0.2, inputs(right_palm=(0.45, -0.25, 0.8)))
    assert mm.support.version == v + 1                          # nothing changed since
    clock.run(0.03, inputs(right_palm=(0.40, -0.25, 0.8)))   # the palm slid 5 cm
    assert mm.support.version == v + 2

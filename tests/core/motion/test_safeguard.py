"""The slip safeguard, fall detection and the stable-stand conditions (thesis 3.2.1, 4.3.2, 4.4)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from escher_core.dcm import dcm, omega
from escher_core.motion.support import convex_hull, signed_distance
from escher_core.motion import MotionCode, MotionManager, Reply
from tests.core.motion.support import FEET, Clock, drive, inputs, new_manager, ok


def test_hand_moving_faster_than_0p1_ends_multi_contact():
    mm, clock = drive("multi_contact")
    clock.run(1.5)
    assert mm.output().hands["right_hand"].normal_force == 15.0
    clock.run(0.5, inputs(speeds=(0.0, 0.09)))              # below the threshold: stays
    assert mm.behavior == "multi_contact"
    outs = clock.run(0.1, inputs(speeds=(0.0, 0.15)), until=lambda o: o.behavior != "multi_contact")
    out = outs[-1]
    assert out.behavior == "stand_manipulate"
    assert out.hand_contacts == {} and "right_hand" not in out.contacts
    assert out.hands["right_hand"].normal_force == 0.0 and out.hands["right_hand"].weight == 0.0
    assert out.code == MotionCode.SLIP_DETECTED and "0.150 m/s" in out.message and "right_hand" in out.message
    # tripped after the debounce time, not before
    t_trip = out.t - outs[0].t + 0.001
    assert mm.config.slip_debounce_time - 0.0015 <= t_trip <= mm.config.slip_debounce_time + 0.0015
    assert mm.output().controller_active                     # the robot keeps standing on its feet


def test_contact_signalled_in_mid_air_trips_during_loading():
    """The thesis's failure case: the hand is pushed into nothing and accelerates away."""
    mm, clock = drive("stand_manipulate")
    ok(mm.set_contact("right_hand", True, 15.0))
    speeds = iter(np.linspace(0.0, 0.5, 500))                 # hand speed grows as it is loaded
    for _ in range(500):
        clock.t = round(clock.t + 0.001, 9)
        out = mm.tick(clock.t, inputs(speeds=(0.0, float(next(speeds)))))
        if out.behavior != "multi_contact":
            break
    assert out.behavior == "stand_manipulate" and out.hand_contacts == {}
    assert out.hands["right_hand"].normal_force < 15.0 and out.code == MotionCode.SLIP_DETECTED


def test_short_speed_spike_does_not_trip():
    mm, clock = drive("multi_contact")
    clock.run(0.005, inputs(speeds=(0.0, 0.5)))               # 5 ms < 20 ms debounce
    clock.run(0.1)
    assert mm.behavior == "multi_contact"


def test_suspend_and_resume():
    mm, clock = drive("multi_contact")
    clock.run(1.5)
    assert mm.suspend_slip_safeguard(True, by="friction_estimator").success
    assert mm.output().slip_safeguard_suspended
    clock.run(0.5, inputs(speeds=(0.0, 0.3)))                 # slides on purpose
    assert mm.behavior == "multi_contact" and mm.output().hands["right_hand"].normal_force == 15.0
    assert mm.suspend_slip_safeguard(False) == Reply.ok("slip safeguard resumed")
    clock.run(0.1, inputs(speeds=(0.0, 0.3)))
    assert mm.behavior == "stand_manipulate"
    assert not mm.output().slip_safeguard_suspended


def test_suspension_needs_and_ends_with_multi_contact():
    mm, clock = drive("stand_manipulate")
    before = mm.output()
    reply = mm.suspend_slip_safeguard(True)
    assert not reply.success and reply.code == MotionCode.WRONG_BEHAVIOR and mm.output() == before
    assert mm.suspend_slip_safeguard("yes").code == MotionCode.INVALID_REQUEST
    ok(mm.set_contact("right_hand", True, 15.0))
    clock.run(1.6)
    ok(mm.suspend_slip_safeguard(True))
    ok(mm.request_behavior("stand_manipulate"))
    clock.run(2.0)
    assert mm.behavior == "stand_manipulate" and not mm.safeguard.suspended


def test_moving_hand_cannot_be_signalled_in_contact():
    mm, clock = drive("stand_manipulate")
    clock.run(0.05, inputs(speeds=(0.0, 0.3)))
    before = mm.output()
    reply = mm.set_contact("right_hand", True, 15.0)
    assert not reply.success and reply.code == MotionCode.HAND_MOVING and mm.output() == before


def test_stale_state_estimate_deloads():
    mm, clock = drive("multi_contact")
    clock.run(1.5)
    t = clock.t
    for i in range(1, 3000):                                  # ticks with no estimate at all
        out = mm.tick(t + i * 0.001, None)
        if out.behavior != "multi_contact":
            break
    assert out.behavior == "stand_manipulate"
    assert (i * 0.001) >= mm.config.state_timeout + 1.0       # timeout, then a >= 1 s deload
    assert out.code == MotionCode.HAND_RELEASED


def test_fall_by_dcm_margin_and_by_tilt():
    mm, clock = drive("stand")
    # FEET x edge at 0.14 m: 0.04 m outside is within the 0.05 m margin
    clock.run(0.3, inputs(dcm=(0.18, 0.0)))
    assert mm.behavior == "stand"
    clock.run(0.3, inputs(dcm=(0.21, 0.0)))
    assert mm.behavior == "fall" and mm.output().code == MotionCode.FALL_DETECTED
    assert "outside the support region" in mm.output().message
    mm, clock = drive("stand")
    a = 0.5 * 0.55
    clock.run(0.3, inputs(quat=(math.sin(a), 0.0, 0.0, math.cos(a))))   # 0.55 rad < 0.6 rad
    assert mm.behavior == "stand"
    a = 0.5 * 0.7
    clock.run(0.3, inputs(quat=(0.0, math.sin(a), 0.0, math.cos(a))))   # 0.7 rad pitch
    assert mm.behavior == "fall" and mm.output().code == MotionCode.FALL_DETECTED and "tilt" in mm.output().message


def test_fall_needs_the_condition_for_the_debounce_time():
    mm, clock = drive("stand")
    clock.run(0.03, inputs(dcm=(0.5, 0.0)))     # 30 ms < 50 ms
    clock.run(0.1)
    assert mm.behavior == "stand"


def test_hand_contact_enlarges_the_support_region_by_what_its_force_and_friction_hold():
    # a 50 N hand on the table at (0.45, -0.25, 0.8), mu 0.2: the static-equilibrium region reaches
    # about 0.03 m past the toes (x = 0.14), not the hull of feet and palm
    mm, clock = drive("stand_manipulate")
    ok(mm.set_contact("right_hand", True, 50.0))
    clock.run(2.6)
    clock.run(0.3, inputs(dcm=(0.21, -0.08)))       # 0.07 m past the toes, 0.04 m outside the region
    assert mm.behavior == "multi_contact"
    mm, clock = drive("stand_manipulate")
    clock.run(0.3, inputs(dcm=(0.21, -0.08)))       # feet only: 0.07 m outside, beyond the 0.05 m margin
    assert mm.behavior == "fall"
    # inside the hull of feet and palm, but no 50 N hand holds the CoM there (the hull was optimistic)
    mm, clock = drive("stand_manipulate")
    ok(mm.set_contact("right_hand", True, 50.0))
    clock.run(2.6)
    clock.run(0.3, inputs(dcm=(0.25, -0.08)))
    assert mm.behavior == "fall" and "outside the support region" in mm.output().message


def test_stable_stand_conditions():
    mm = MotionManager()
    mm.tick(0.0, None)
    assert mm.request_behavior("stand").code == MotionCode.NO_STATE_ESTIMATE
    clock = Clock(mm, 0.0)
    mm.tick(0.7, None)                                         # the estimate ages past state_timeout
    assert mm.request_behavior("stand").code == MotionCode.NO_STATE_ESTIMATE
    clock.t = 0.7
    clock.run(0.05, inputs(dcm=(0.139, 0.0)))                  # 1 mm inside: below the 1 cm margin
    reply = mm.request_behavior("stand")
    assert not reply.success and reply.code == MotionCode.NOT_STABLE and "DCM" in reply.message
    clock.run(0.05)
    ok(mm.request_behavior("stand"))
    reply = mm.request_behavior("stand_manipulate")            # just entered stand
    assert not reply.success and reply.code == MotionCode.NOT_STABLE and "stood for" in reply.message
    clock.run(mm.config.min_stand_time)
    ok(mm.request_behavior("stand_manipulate"))


def test_auto_stand():
    mm, clock = new_manager(auto_stand_time=0.2)
    clock.run(0.1)
    assert mm.behavior == "stand_prep"
    outs = clock.run(0.2)
    assert [e.code for o in outs for e in o.events if e.code == MotionCode.AUTO_STAND] == [MotionCode.AUTO_STAND]
    assert mm.behavior == "stand" and mm.output().controller_active


def test_support_geometry():
    hull = convex_hull(FEET)
    assert len(hull) == 4
    assert signed_distance((0.03, 0.0), hull) == pytest.approx(0.11)      # to the x edges at -0.08 / 0.14
    assert signed_distance((0.24, 0.0), hull) == pytest.approx(-0.10)
    assert signed_distance((0.24, 0.26), hull) == pytest.approx(-math.hypot(0.1, 0.1))
    # DCM of a CoM 0.9 m above the ground moving at 0.3 m/s: x + 0.3 / sqrt(9.81 / 0.9)
    xi = dcm((0.0, 0.0, 0.9), (0.3, 0.0, 0.0), omega(0.9 - 0.0, 9.81))
    assert xi[0] == pytest.approx(0.3 / math.sqrt(9.81 / 0.9))


def test_slip_on_one_of_two_hands_drops_it_and_deloads_the_other():
    mm, clock = drive("multi_contact")
    ok(mm.set_contact("left_hand", True, 10.0))
    clock.run(1.6)
    assert set(mm.output().hand_contacts) == {"left_hand", "right_hand"}
    clock.run(0.03, inputs(speeds=(0.0, 0.2)))
    out = mm.output()
    assert "right_hand" not in out.hand_contacts and "right_hand" not in out.contacts   # dropped at once
    assert out.hands["left_hand"].phase == "deloading" and out.behavior == "multi_contact"
    f_left = out.hands["left_hand"].normal_force
    assert 0.0 < f_left <= 10.0
    clock.run(2.0, until=lambda o: o.behavior == "stand_manipulate")
    assert mm.behavior == "stand_manipulate" and mm.output().hand_contacts == {}


def test_time_going_back_holds_the_ramps():
    mm, clock = drive("multi_contact")
    clock.run(0.5)
    f = mm.output().hands["right_hand"].normal_force
    out = mm.tick(clock.t - 10.0, inputs())            # a sim reset: no jump in the setpoint
    assert out.hands["right_hand"].normal_force == f
    assert any(e.code == MotionCode.TIME_WENT_BACK for e in out.events)
    assert out.behavior == "multi_contact"

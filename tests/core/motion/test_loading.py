"""Multi-contact loading and deloading of a hand (thesis 4.3.2)."""
from __future__ import annotations

import numpy as np
import pytest

from escher_core.motion import MotionCode, MotionConfig, Reply
from tests.core.motion.support import DT, drive, ok


def loading_trace(clock, duration):
    outs = clock.run(duration)
    t = np.array([o.t for o in outs])
    f = np.array([o.hands["right_hand"].normal_force for o in outs])
    w = np.array([o.hands["right_hand"].weight for o in outs])
    c = np.array([o.contacts.get("right_hand", -1.0) for o in outs])
    return t, f, w, c, outs


def test_loading_to_15N_takes_at_least_one_second():
    mm, clock = drive("stand_manipulate")
    t0 = clock.t
    msg = ok(mm.set_contact("right_hand", True, 15.0))
    assert "15.0 N" in msg and mm.behavior == "multi_contact"
    t, f, w, c, outs = loading_trace(clock, 2.5)
    reached = t[np.argmax(f >= 15.0 - 1e-9)]
    assert f.max() == pytest.approx(15.0, abs=1e-9)
    # loading time: >= 1 s, and = load_ramp_time (1.5 s default) within one tick
    assert reached - t0 >= 1.0
    assert reached - t0 == pytest.approx(mm.config.load_ramp_time, abs=2 * DT)
    # monotone ramps, force rate within the arm limit (N/s)
    assert np.all(np.diff(f) >= -1e-12) and np.all(np.diff(w) >= -1e-12)
    assert np.max(np.diff(f)) / DT <= mm.config.max_hand_force_rate + 1e-6
    # the contact weight leads the force: the contact is never asked for more than its loading
    assert np.all(f <= w * 15.0 + 1e-9)
    # the controller gets the hand contact with the ramping weight, and the wrench along palm z
    assert np.allclose(c, w)
    assert outs[-1].hands["right_hand"].force == (0.0, 0.0, 15.0)
    assert outs[-1].hands["right_hand"].phase == "loaded" and outs[-1].hands["right_hand"].weight == 1.0


def test_force_rate_limit_stretches_the_ramp():
    mm, clock = drive("stand_manipulate", load_ramp_time=1.0, max_hand_force_rate=5.0)
    t0 = clock.t
    ok(mm.set_contact("right_hand", True, 15.0))
    t, f, w, c, _ = loading_trace(clock, 4.0)
    reached = t[np.argmax(f >= 15.0 - 1e-9)]
    assert reached - t0 == pytest.approx(15.0 / 5.0, abs=2 * DT)     # 3 s at 5 N/s
    assert np.max(np.diff(f)) / DT <= 5.0 + 1e-6


def test_ramp_time_below_one_second_is_rejected():
    with pytest.raises(ValueError, match="load_ramp_time"):
        MotionConfig.load(load_ramp_time=0.5)


def test_multi_contact_raises_the_hand_task_weight():
    mm, clock = drive("stand_manipulate")
    free, contact = mm.config.hand_task_weight_free, mm.config.hand_task_weight_contact
    assert mm.output().hands["right_hand"].task_weight == free
    ok(mm.set_contact("right_hand", True, 15.0))
    clock.run(0.75)
    mid = mm.output().hands["right_hand"].task_weight
    assert free < mid < contact
    clock.run(1.0)
    out = mm.output()
    assert out.hands["right_hand"].task_weight == pytest.approx(contact)
    assert out.hands["left_hand"].task_weight == free          # the other arm stays teleoperable


def test_leaving_deloads_before_the_contact_is_dropped():
    mm, clock = drive("multi_contact")
    clock.run(1.5)                                          # fully loaded
    assert mm.output().hands["right_hand"].normal_force == 15.0
    t0 = clock.t
    ok(mm.request_behavior("stand_manipulate"))
    assert mm.behavior == "multi_contact"                   # not yet: deloading
    outs = clock.run(3.0)
    f = np.array([o.hands["right_hand"].normal_force for o in outs])
    in_set = np.array(["right_hand" in o.contacts for o in outs])
    behaviors = [o.behavior for o in outs]
    i_drop = int(np.argmin(in_set))                         # first tick without the hand contact
    assert not in_set[i_drop] and np.all(in_set[:i_drop])
    # deloaded to 0 N (and weight 0) on the tick before the contact is dropped
    assert f[i_drop - 1] == 0.0 and outs[i_drop - 1].contacts["right_hand"] == 0.0
    assert np.all(f[:i_drop - 1] > 0.0) and np.all(np.diff(f[:i_drop]) < 0.0)   # force only goes down
    assert np.max(-np.diff(f[:i_drop])) / DT <= mm.config.max_hand_force_rate + 1e-6
    assert outs[i_drop - 1].t - t0 >= 1.0                    # deloading is slow too
    assert behaviors[i_drop] == "stand_manipulate" and all(b == "multi_contact" for b in behaviors[:i_drop])
    assert outs[-1].contacts == {"left_foot": 1.0, "right_foot": 1.0}
    # while deloading, the hand's weight never exceeds what its remaining force needs
    w = np.array([o.hands["right_hand"].weight for o in outs[:i_drop]])
    assert np.allclose(w, f[:i_drop] / 15.0, atol=1e-9)


def test_releasing_the_hand_returns_to_stand_manipulate():
    mm, clock = drive("multi_contact")
    clock.run(1.5)
    msg = ok(mm.set_contact("right_hand", False))
    assert "deloading" in msg
    assert mm.set_contact("right_hand", False) == Reply.ok("right_hand is already deloading")
    # no new contact while leaving
    reply = mm.set_contact("left_hand", True, 10.0)
    assert not reply.success and reply.code == MotionCode.LEAVING_MULTI_CONTACT
    clock.run(2.0, until=lambda o: o.behavior == "stand_manipulate")
    assert mm.behavior == "stand_manipulate" and mm.output().hand_contacts == {}


def test_retarget_and_second_hand():
    mm, clock = drive("multi_contact")
    clock.run(1.5)
    ok(mm.set_contact("right_hand", True, 20.0))
    outs = clock.run(1.6)
    f = np.array([o.hands["right_hand"].normal_force for o in outs])
    assert f[-1] == pytest.approx(20.0) and np.max(np.diff(f)) / DT <= mm.config.max_hand_force_rate + 1e-6
    assert np.argmax(f >= 20.0 - 1e-9) * DT >= 1.0 - 2 * DT        # 5 N more, still over >= 1 s
    ok(mm.set_contact("left_hand", True, 0.0))                            # 0 N selects the default
    clock.run(2.0)
    out = mm.output()
    assert out.hands["left_hand"].normal_force == pytest.approx(mm.config.default_normal_force)
    assert set(out.hand_contacts) == {"left_hand", "right_hand"}
    assert out.contacts["left_hand"] == 1.0 and out.contacts["right_hand"] == 1.0

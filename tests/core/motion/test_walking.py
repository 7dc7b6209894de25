"""The locomotion machine walking and stepping (motion/walking.py through the MotionManager):
walk_to and footsteps checked and planned, refused with a code and the reason (wrong behavior,
beyond the step limits, not stable, a walk under way, multi_contact), and followed through the
controller's WalkStatus (gait phase, steps done / planned, done, failed)."""
from __future__ import annotations

import dataclasses
import math

import pytest

from escher_core.locomotion.runner import WalkState, WalkStatus
from escher_core.motion import MotionCode
from tests.core.motion.support import inputs, new_manager, ok

SOLES = {"left": (0.03, 0.10, 0.0, 0.0), "right": (0.03, -0.10, 0.0, 0.0)}   # on support.FEET


def walk_inputs(status=None, dcm=(0.03, 0.0)):
    return dataclasses.replace(inputs(dcm=dcm), sole_poses=SOLES, walk_status=status)


def in_behavior(*path):
    mm, clock = new_manager()
    clock.run(0.05, walk_inputs())
    for b in path:
        ok(mm.request_behavior(b))
        clock.run(0.6, walk_inputs())
    return mm, clock


def status(mm, state, phase="standing", done=0, message=""):
    return WalkStatus(mm.walking.plan_id, state, phase, done, mm.walking.steps_planned, message, 1.0)


def test_walk_to_plans_world_footsteps_with_their_timing_and_starts_after_a_delay():
    mm, clock = in_behavior("stand", "walk")
    answer = mm.walk_to(1.0, 0.0, 0.0)
    assert answer.reply.success and answer.reply.code == MotionCode.OK, answer
    out = mm.output()
    plan = out.footstep_plan
    assert plan.plan_id == answer.plan_id == out.plan_id and answer.steps == len(plan.steps) == out.steps_planned
    assert plan.start_time == pytest.approx(clock.t + mm.walking.config.walk_start_delay)
    assert all(s.single_support == 0.6 and s.double_support == 0.15 for s in plan.steps)
    assert plan.steps[-1].x == pytest.approx(0.03 + 1.0) and plan.steps[0].side == "left"
    assert answer.duration == pytest.approx(plan.duration) and answer.duration > 4.0
    # a different step time and length give a different plan
    mm2, _ = in_behavior("stand", "walk")
    slow = mm2.walk_to(1.0, 0.0, 0.0, step_length=0.2, step_duration=0.8)
    assert slow.steps > answer.steps and all(s.single_support == 0.8 for s in mm2.output().footstep_plan.steps)


@pytest.mark.parametrize("path,call,code,words", [
    (("stand",), ("walk_to", 1.0, 0.0, 0.0), MotionCode.WRONG_BEHAVIOR, "walk_to is taken in walk"),
    (("stand", "walk"), ("footsteps", [("left", 0.2, 0.1, 0.0)]), MotionCode.WRONG_BEHAVIOR, "step"),
    (("stand", "step"), ("walk_to", 1.0, 0.0, 0.0), MotionCode.WRONG_BEHAVIOR, "walk"),
    (("stand", "walk"), ("walk_to", 1.0, 0.0, 0.0, 0.5), MotionCode.BEYOND_LIMITS, "max_step_length"),
    (("stand", "walk"), ("walk_to", 40.0, 0.0, 0.0), MotionCode.BEYOND_LIMITS, "max_steps"),
    (("stand", "walk"), ("walk_to", math.nan, 0.0, 0.0), MotionCode.INVALID_REQUEST, "finite"),
    (("stand", "walk"), ("walk_to", 0.0, 0.0, 0.0), MotionCode.INVALID_REQUEST, "nothing to walk"),
    (("stand", "step"), ("footsteps", [("left", 0.5, 0.1, 0.0)]), MotionCode.BEYOND_LIMITS, "max_length"),
    (("stand", "step"), ("footsteps", [("left", 0.2, 0.0, 0.0)]), MotionCode.BEYOND_LIMITS, "lateral"),
    (("stand", "step"), ("footsteps", [("middle", 0.2, 0.1, 0.0)]), MotionCode.INVALID_REQUEST, "side"),
    (("stand", "step"), ("footsteps", []), MotionCode.INVALID_REQUEST, "at least one"),
])
def test_refusals_name_the_reason_and_change_nothing(path, call, code, words):
    mm, _ = in_behavior(*path)
    before = mm.output()
    answer = getattr(mm, call[0])(*call[1:])
    assert not answer.reply.success and answer.reply.code == code and words in answer.reply.message, answer
    assert mm.output() == before and answer.plan_id == 0


def test_walking_is_refused_in_multi_contact_and_when_not_stable():
    mm, clock = in_behavior("stand", "stand_manipulate")
    ok(mm.set_contact("right_hand", True, 15.0))
    answer = mm.walk_to(1.0, 0.0, 0.0)
    assert answer.reply.code == MotionCode.WRONG_BEHAVIOR and "a hand is loaded" in answer.reply.message
    mm, clock = in_behavior("stand", "walk")
    clock.run(0.01, walk_inputs(dcm=(0.30, 0.0)))        # the DCM past the toes
    answer = mm.walk_to(1.0, 0.0, 0.0)
    assert answer.reply.code == MotionCode.NOT_STABLE and "not stable" in answer.reply.message
    mm, clock = in_behavior("stand", "walk")
    clock.run(0.6, inputs())                             # kinematics stopped giving the soles
    assert mm.walk_to(1.0, 0.0, 0.0).reply.code == MotionCode.NO_STATE_ESTIMATE


def test_the_walk_is_followed_through_the_controllers_status():
    mm, clock = in_behavior("stand", "walk")
    answer = mm.walk_to(0.6, 0.0, 0.0)
    assert mm.walk_to(0.6, 0.0, 0.0).reply.code == MotionCode.WALKING        # one walk at a time
    refused = mm.request_behavior("stand")
    assert refused.code == MotionCode.WALKING and mm.behavior == "walk"
    assert mm.request_behavior("walk_manipulate").success                   # the legs go on
    outs = clock.run(0.05, walk_inputs(status(mm, WalkState.WAITING)))
    assert outs[-1].gait_phase == "standing"
    outs = clock.run(0.05, walk_inputs(status(mm, WalkState.WALKING, "double_support")))
    assert any(e.code == MotionCode.WALK_STARTED for o in outs for e in o.events)
    outs = clock.run(0.05, walk_inputs(status(mm, WalkState.WALKING, "single_support_right", 1)))
    assert (outs[-1].gait_phase, outs[-1].steps_done, outs[-1].steps_planned) == ("single_support_right", 1,
                                                                                   answer.steps)
    outs = clock.run(0.05, walk_inputs(status(mm, WalkState.DONE, "standing", answer.steps, "done")))
    assert outs[-1].code == MotionCode.WALK_DONE and outs[-1].gait_phase == "standing"
    assert outs[-1].steps_done == answer.steps and not mm.walking.running
    assert mm.request_behavior("stand_manipulate").success


def test_a_walk_the_controller_never_takes_or_gives_up_has_failed():
    mm, clock = in_behavior("stand", "walk")
    mm.walk_to(0.6, 0.0, 0.0)
    outs = clock.run(1.5, walk_inputs())
    assert any(e.code == MotionCode.WALK_FAILED and "did not take" in e.message for o in outs for e in o.events)
    assert not mm.walking.running and mm.request_behavior("stand").success
    mm, clock = in_behavior("stand", "walk")
    mm.walk_to(0.6, 0.0, 0.0)
    outs = clock.run(0.05, walk_inputs(status(mm, WalkState.FAILED, message="joint hold")))
    assert outs[-1].code == MotionCode.WALK_FAILED and "joint hold" in outs[-1].message


def test_a_fall_ends_the_walk():
    mm, clock = in_behavior("stand", "walk")
    mm.walk_to(0.6, 0.0, 0.0)
    clock.run(0.2, walk_inputs(status(mm, WalkState.WALKING, "single_support_right"), dcm=(0.40, 0.0)))
    assert mm.behavior == "fall" and not mm.walking.running and mm.output().gait_phase == "standing"

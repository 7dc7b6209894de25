"""Footstep planning and validation (escher_core.locomotion.footsteps / planner)."""
import math

import numpy as np
import pytest

from escher_core.locomotion.footsteps import (Footstep, LATERAL_SIGN, OTHER, Pose2D, Stance, StepLimits,
                                              check_step, steps_from_stance_frame, validate_footsteps)
from escher_core.locomotion.planner import plan_footsteps

LIMITS = StepLimits()


def _stance(x=0.0, y=0.0, yaw=0.0, width=0.2):
    f = Pose2D(x, y, yaw)
    return Stance({s: Footstep.at(s, f.offset(LATERAL_SIGN[s] * width / 2)) for s in ("left", "right")})


def _relatives(steps, stance):
    out = []
    for s in steps:
        base = stance.feet[OTHER[s.side]]
        out.append((s.side, base.pose.relative(s.pose)))
        stance = stance.after(s)
    return out, stance


@pytest.mark.parametrize("goal", [Pose2D(2.0, 0.0, 0.0), Pose2D(0.0, 0.0, math.pi / 2), Pose2D(0.0, 0.5, 0.0),
                                  Pose2D(0.0, -0.5, 0.0), Pose2D(-0.6, 0.0, 0.0), Pose2D(1.0, 0.8, -1.0)])
def test_plan_reaches_the_goal_within_the_limits(goal):
    stance = _stance(0.3, -0.2, 0.4)
    steps = plan_footsteps(goal, stance, LIMITS)
    rel, final = _relatives(steps, stance)
    want = stance.frame.compose(goal)
    got = final.frame
    assert math.hypot(got.x - want.x, got.y - want.y) < 1e-9
    assert abs(math.remainder(got.yaw - want.yaw, 2 * math.pi)) < 1e-9
    # final feet side by side at the nominal width, parallel
    lr = final.feet["right"].pose.relative(final.feet["left"].pose)
    assert lr.y == pytest.approx(LIMITS.width) and abs(lr.x) < 1e-9 and abs(lr.yaw) < 1e-9
    for side, r in rel:
        assert r.x <= LIMITS.max_length + 1e-9 and r.x >= -LIMITS.max_backward - 1e-9
        assert LIMITS.min_width - 1e-9 <= LATERAL_SIGN[side] * r.y <= LIMITS.max_width + 1e-9
        assert abs(r.yaw) <= LIMITS.max_turn + 1e-9
    assert [s.side for s in steps] == [steps[0].side if k % 2 == 0 else OTHER[steps[0].side]
                                       for k in range(len(steps))]


def test_forward_walk_uses_the_fewest_steps_the_reach_allows():
    steps = plan_footsteps(Pose2D(2.0, 0.0, 0.0), _stance(), LIMITS)
    n = math.ceil(2.0 / LIMITS.max_length - 1e-9)
    assert len(steps) == n + 1                   # n advancing steps and the closing one
    rel, _ = _relatives(steps, _stance())
    assert all(r.x == pytest.approx(2.0 / n) for _, r in rel[1:-1])


def test_turn_and_sidestep_open_with_the_foot_on_that_side():
    assert plan_footsteps(Pose2D(0.0, 0.0, 1.0), _stance(), LIMITS)[0].side == "left"
    assert plan_footsteps(Pose2D(0.0, 0.0, -1.0), _stance(), LIMITS)[0].side == "right"
    side = plan_footsteps(Pose2D(0.0, -0.5, 0.0), _stance(), LIMITS)
    assert side[0].side == "right"
    rel, _ = _relatives(side, _stance())
    # the closing foot never narrows the stance below the nominal width
    assert min(LATERAL_SIGN[s] * r.y for s, r in rel) == pytest.approx(LIMITS.width)


def test_shorter_step_length_gives_more_steps():
    short = plan_footsteps(Pose2D(1.0, 0.0, 0.0), _stance(), LIMITS.with_overrides(max_length=0.1))
    assert len(short) == 11


def test_bad_goals_are_refused_with_the_reason():
    with pytest.raises(ValueError, match="nothing to walk"):
        plan_footsteps(Pose2D(0.0, 0.0, 0.0), _stance(), LIMITS)
    with pytest.raises(ValueError, match="finite"):
        plan_footsteps(Pose2D(float("nan"), 0.0, 0.0), _stance(), LIMITS)
    with pytest.raises(ValueError, match="max_steps"):
        plan_footsteps(Pose2D(50.0, 0.0, 0.0), _stance(), LIMITS)
    with pytest.raises(ValueError, match="yaw"):
        plan_footsteps(Pose2D(0.0, 0.0, 4.0), _stance(), LIMITS)


@pytest.mark.parametrize("item, why", [
    (("left", 0.6, 0.1, 0.0), "max_length"),
    (("left", -0.3, 0.1, 0.0), "max_backward"),
    (("left", 0.1, -0.1, 0.0), "lateral spacing"),      # a left foot on the right of the right foot
    (("left", 0.1, 0.6, 0.0), "lateral spacing"),
    (("left", 0.1, 0.1, math.radians(30)), "max_turn"),
    (("right", 0.0, 0.08, 0.0), "lateral spacing"),
    (("left", 0.0, float("inf"), 0.0), "finite"),
    (("middle", 0.0, 0.1, 0.0), "side"),
    (("left", 0.1), "expected"),
])
def test_explicit_list_errors_name_the_step_and_the_limit(item, why):
    stance = _stance()
    good = ("right", 0.2, -0.1, 0.0)
    with pytest.raises(ValueError, match=why):
        validate_footsteps(steps_from_stance_frame([good, item], stance), stance, LIMITS)


def test_colliding_soles_are_refused():
    stance = _stance()
    lim = LIMITS.with_overrides(min_width=0.05)
    # parallel at 0.10 m spacing (soles 0.12 m wide) and turned 20 deg toes-in at 0.14 m: both overlap
    for step in (Footstep("left", 0.0, 0.0, 0.0), Footstep("left", 0.0, 0.04, -math.radians(20))):
        with pytest.raises(ValueError, match="collide"):
            check_step(step, stance, lim)
    check_step(Footstep("left", 0.0, 0.04, 0.0), stance, lim)      # parallel at 0.14 m: 2 cm apart


def test_explicit_list_in_the_stance_frame_and_counts():
    stance = _stance(1.0, 2.0, math.pi / 2)
    steps = steps_from_stance_frame([("left", 0.2, 0.1, 0.0), ("right", 0.4, -0.1, 0.0)], stance)
    assert steps[0].x == pytest.approx(0.9) and steps[0].y == pytest.approx(2.2)
    assert validate_footsteps(steps, stance, LIMITS) == steps
    with pytest.raises(ValueError, match="at least one"):
        validate_footsteps([], stance, LIMITS)
    with pytest.raises(ValueError, match="max_steps"):
        validate_footsteps(steps * 40, stance, LIMITS)


def test_limits_are_checked():
    with pytest.raises(ValueError, match="max_length"):
        StepLimits(max_length=-0.1)
    with pytest.raises(ValueError, match="min_width <= width"):
        StepLimits(width=0.5)
    with pytest.raises(ValueError, match="timing"):
        StepLimits(single_support=0.1)


def test_sole_size_matches_the_robot_model():
    from escher_core.model import RobotModel

    pts = RobotModel().contacts["left_foot"].points
    assert np.ptp(pts[:, 0]) == pytest.approx(LIMITS.foot_length)
    assert np.ptp(pts[:, 1]) == pytest.approx(LIMITS.foot_width)


def test_a_step_onto_another_level_is_refused_but_estimate_noise_is_not():
    """Flat ground only: a 2 cm step up is refused, naming the heights; the soles of one floor as a
    state estimate sees them (1 mm apart) are the same level (FLAT_GROUND_TOLERANCE, 5 mm)."""
    stance = _stance()
    with pytest.raises(ValueError, match="only flat ground"):
        check_step(Footstep("left", 0.2, 0.2, 0.0, z=0.02), stance, LIMITS)
    check_step(Footstep("left", 0.2, 0.2, 0.0, z=0.001), stance, LIMITS)

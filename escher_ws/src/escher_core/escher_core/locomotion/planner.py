"""Footstep planning: a goal pose of the stance frame -> a footstep sequence within the limits.

    steps = plan_footsteps(Pose2D(2.0, 0.0, 0.0), stance, StepLimits())

The stance frame moves on a straight line from the start to the goal (in the start's stance frame)
while its heading turns uniformly. Step k of N lands its foot at the k-th frame, offset half the
nominal width to its own side; forward travel and turning advance on every step, sideways travel
only on the steps of the foot on that side (the other foot then closes to the nominal width, so no
step ever narrows the stance). A last step brings the trailing foot next to the leading one. N is
the smallest count whose every step passes `check_step` (footsteps.py).
"""
from __future__ import annotations

import math

from escher_core.locomotion.footsteps import (OTHER, Footstep, LATERAL_SIGN, Pose2D, Stance, StepLimits,
                                              validate_footsteps)

GOAL_TOLERANCE = (1e-3, math.radians(0.1))   # m, rad: a goal this close to the stance is no walk


def first_side(goal: Pose2D) -> str:
    """The foot that opens the walk: the one on the side of the sideways travel, else of the turn."""
    if abs(goal.y) > GOAL_TOLERANCE[0]:
        return "left" if goal.y > 0 else "right"
    if abs(goal.yaw) > GOAL_TOLERANCE[1]:
        return "left" if goal.yaw > 0 else "right"
    return "left"


def _candidate(goal: Pose2D, stance: Stance, limits: StepLimits, n: int) -> list[Footstep]:
    frame0, z = stance.frame, stance.z
    side = first_side(goal)
    lateral_side = "left" if goal.y > 0 else "right"
    sides = [side if k % 2 == 0 else OTHER[side] for k in range(n)]
    n_lat = max(1, sum(s == lateral_side for s in sides))
    steps, lat_done, frame = [], 0, frame0
    for k, s in enumerate(sides, start=1):
        lat_done += s == lateral_side
        f = k / n
        frame = frame0.compose(Pose2D(f * goal.x, lat_done / n_lat * goal.y, f * goal.yaw))
        steps.append(Footstep.at(s, frame.offset(LATERAL_SIGN[s] * 0.5 * limits.width), z))
    last = OTHER[sides[-1]]
    steps.append(Footstep.at(last, frame.offset(LATERAL_SIGN[last] * 0.5 * limits.width), z))
    return steps


def plan_footsteps(goal: Pose2D, stance: Stance, limits: StepLimits) -> list[Footstep]:
    """Footsteps (world) that take the stance frame to `goal` (given in the current stance frame).

    ValueError when the goal is the current stance, is not finite, or needs more than
    limits.max_steps steps."""
    vals = (goal.x, goal.y, goal.yaw)
    if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in vals):
        raise ValueError(f"walk goal must be finite x, y (m) and yaw (rad), got {vals}")
    if abs(goal.yaw) > math.pi + 1e-9:
        raise ValueError(f"walk goal yaw must be in [-pi, pi] rad, got {goal.yaw!r}")
    if math.hypot(goal.x, goal.y) < GOAL_TOLERANCE[0] and abs(goal.yaw) < GOAL_TOLERANCE[1]:
        raise ValueError("walk goal is the current stance (within 1 mm and 0.1 deg): nothing to walk")
    # lower bound on the count from the per-step reach, then the first count that passes
    n0 = max(1, math.ceil(abs(goal.x) / limits.max_length - 1e-9),
             math.ceil(abs(goal.yaw) / limits.max_turn - 1e-9))
    last_error = None
    for n in range(n0, limits.max_steps):
        steps = _candidate(goal, stance, limits, n)
        if len(steps) > limits.max_steps:
            break
        try:
            return validate_footsteps(steps, stance, limits)
        except ValueError as e:
            last_error = e
    raise ValueError(f"walk goal ({goal.x:.3f} m, {goal.y:.3f} m, {math.degrees(goal.yaw):.1f} deg) cannot "
                     f"be reached within max_steps {limits.max_steps} under the step limits"
                     + (f" (last try: {last_error})" if last_error else ""))

"""How well a walk went: where the pelvis ended against where the plan meant it to, and how fast.

The goal is a pose of the stance frame (the soles' midpoint, mean heading). The pelvis is meant to
end where it started relative to the stance frame: expected = goal frame composed with the
pelvis's start pose in the start stance frame. Distances m, angles deg, times s (robot time).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from escher_core.locomotion.footsteps import Pose2D

POSITION_TOLERANCE = 0.05     # m, final pelvis position (issue 13 acceptance)
YAW_TOLERANCE = 3.0           # deg, final pelvis heading
FALL_HEIGHT = 0.7             # m: a pelvis below this has fallen (standing: 0.98 m)


@dataclass(frozen=True)
class WalkReport:
    success: bool                  # finished, no fall, final pose within the tolerances
    fell: bool
    finished: bool                 # every step landed and the DCM came to rest
    steps: int
    distance_m: float              # pelvis start -> end, straight line
    final_position_error_m: float
    final_yaw_error_deg: float
    duration_s: float              # robot time from the start of the walk until it came to rest
    mean_speed_mps: float          # distance_m / duration_s
    wall_time_s: float

    def as_dict(self) -> dict:
        return asdict(self)


def expected_pelvis(start_frame: Pose2D, start_pelvis: Pose2D, goal_frame: Pose2D) -> Pose2D:
    """Where the pelvis should end: its start pose in the start stance frame, carried to the goal."""
    return goal_frame.compose(start_frame.relative(start_pelvis))


def walk_report(start_frame: Pose2D, start_pelvis: Pose2D, goal_frame: Pose2D, end_pelvis: Pose2D,
                steps: int, duration: float, finished: bool, min_pelvis_height: float,
                wall_time: float) -> WalkReport:
    want = expected_pelvis(start_frame, start_pelvis, goal_frame)
    err = math.hypot(end_pelvis.x - want.x, end_pelvis.y - want.y)
    yaw_err = abs(math.degrees(math.remainder(end_pelvis.yaw - want.yaw, 2 * math.pi)))
    dist = math.hypot(end_pelvis.x - start_pelvis.x, end_pelvis.y - start_pelvis.y)
    fell = min_pelvis_height < FALL_HEIGHT
    ok = finished and not fell and err <= POSITION_TOLERANCE and yaw_err <= YAW_TOLERANCE
    return WalkReport(bool(ok), bool(fell), bool(finished), int(steps), dist, err, yaw_err, float(duration),
                      dist / duration if duration > 0 else 0.0, float(wall_time))

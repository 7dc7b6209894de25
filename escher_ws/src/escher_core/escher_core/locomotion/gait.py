"""A walk: footsteps -> timing, swing trajectories, the DCM plan and the pelvis heading.

    walk = WalkPlan.build(steps, stance, com0, limits, GaitParams())

Plan time starts at 0. An initial transfer (double support) moves the DCM over the first stance
foot; then each step k swings its foot over [lift_k, touch_k] (single support) and is followed by a
double support [touch_k, lift_{k+1}] (the last one by the final transfer, which brings the DCM to
rest over the final stance). The eCMP of step k is the stance foot's sole centre (moved
`vrp_inward` m towards the other foot), the last one the final stance frame carrying the CoM's
start offset (so the robot ends standing as it started). The CoM height drops by
`walk_height_change` m during the initial transfer and rises back during the final one: omega
varies with it (height.py).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from escher_core.locomotion.dcm_plan import DcmPlan, plan_dcm
from escher_core.locomotion.footsteps import LATERAL_SIGN, OTHER, Footstep, Pose2D, Stance, StepLimits
from escher_core.locomotion.height import HeightPlan, HeightSegment
from escher_core.locomotion.swing import SwingTrajectory
from escher_core.rotations import wrap_angle
from escher_core.trajectory import min_jerk


@dataclass(frozen=True)
class GaitParams:
    """Walk parameters: times s, lengths m."""

    initial_transfer: float = 0.4     # double support before the first lift-off
    final_transfer: float = 0.5       # double support after the last touchdown
    swing_height: float = 0.06        # sole clearance at mid-swing
    vrp_inward: float = 0.0           # eCMP offset from the sole centre towards the other foot
    walk_height_change: float = -0.02  # CoM height change while walking
    ramp_down: float = 0.08           # the lifting foot's force limit ramps 1 -> 0 over this before lift-off
    ramp_up: float = 0.08             # the landing foot's ramps 0 -> 1 over this after touchdown
    dt: float = 1e-3                  # sampling of the DCM plan
    tail: float = 3.0                 # reference kept after the final transfer (the CoM settles)

    def __post_init__(self):
        for name in ("initial_transfer", "final_transfer", "ramp_down", "ramp_up", "dt", "tail"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0.0):
                raise ValueError(f"gait parameter {name} must be > 0, got {v!r}")
        if not (0.0 <= self.swing_height <= 0.3 and abs(self.walk_height_change) <= 0.15
                and 0.0 <= self.vrp_inward <= 0.05):
            raise ValueError("gait parameters: swing_height in [0, 0.3] m, |walk_height_change| <= 0.15 m, "
                             "vrp_inward in [0, 0.05] m")


@dataclass(frozen=True)
class StepTiming:
    """Plan times (s) of one step: lift-off, touchdown, and the end of the double support after it."""

    lift: float
    touch: float
    end: float


def step_timings(steps, limits: StepLimits, params: GaitParams) -> list[StepTiming]:
    """Plan times of every step: the initial transfer, then per step its single support and the
    double support after it (the step's own times, else the limits' defaults; the last one is the
    final transfer), on the plan's sampling grid."""
    dt = params.dt
    q = lambda x: round(round(x / dt) * dt, 9)  # noqa: E731  (times on the sampling grid)
    t = q(params.initial_transfer)
    timings = []
    for k, s in enumerate(steps):
        ss = s.single_support if s.single_support is not None else limits.single_support
        last = k == len(steps) - 1
        ds = params.final_transfer if last else (s.double_support if s.double_support is not None
                                                  else limits.double_support)
        lift, touch = t, q(t + ss)
        t = q(touch + ds)
        timings.append(StepTiming(lift, touch, t))
    return timings


def smooth_ramp(x: float) -> float:
    """0 -> 1 minimum-jerk ramp for x in [0, 1] (clipped, also against the polynomial's rounding)."""
    return min(max(float(min_jerk(x)[0]), 0.0), 1.0)


class WalkPlan:
    def __init__(self, steps, stance0, timings, swings, dcm: DcmPlan, yaws, params: GaitParams):
        self.steps: list[Footstep] = list(steps)
        self.stance0: Stance = stance0
        self.timings: list[StepTiming] = list(timings)
        self.swings: list[SwingTrajectory] = list(swings)
        self.dcm = dcm
        self._yaws = yaws                    # stance frame heading before step k and after the last
        self.params = params
        self.stances = [stance0]
        for s in self.steps:
            self.stances.append(self.stances[-1].after(s))

    @property
    def duration(self) -> float:
        """s from the start until the DCM is at rest over the final stance."""
        return self.timings[-1].end

    @property
    def final_stance(self) -> Stance:
        return self.stances[-1]

    # ------------------------------------------------------------------ building
    @classmethod
    def build(cls, steps, stance: Stance, com0, limits: StepLimits, params: GaitParams | None = None) -> "WalkPlan":
        """Timing, swings and DCM plan of validated `steps` from `stance`; com0: the CoM now (m, world)."""
        params = params or GaitParams()
        com0 = np.asarray(com0, dtype=float).reshape(3)
        dt = params.dt
        timings = step_timings(steps, limits, params)
        swings, stances = [], [stance]
        for s, tm in zip(steps, timings):
            before = stances[-1].feet[s.side]
            swings.append(SwingTrajectory((before.x, before.y, before.z, before.yaw), (s.x, s.y, s.z, s.yaw),
                                          tm.lift, tm.touch - tm.lift, params.swing_height))
            stances.append(stances[-1].after(s))
        # eCMPs: the stance foot of every step, then the final stance with the CoM's start offset
        points = []
        for k, s in enumerate(steps):
            base = stances[k].feet[OTHER[s.side]]
            inward = -LATERAL_SIGN[base.side] * params.vrp_inward
            p = base.pose.offset(inward)
            points.append((p.x, p.y))
        offset = stance.frame.relative(Pose2D(com0[0], com0[1], stance.frame.yaw))
        final = stances[-1].frame.compose(Pose2D(offset.x, offset.y, 0.0))
        points.append((final.x, final.y))
        switches = [0.5 * (tm.touch + tm.end) for tm in timings]
        windows = [(0.0, timings[0].lift)] + [(tm.touch, tm.end) for tm in timings]
        z_g = stance.z
        dz = params.walk_height_change
        height = HeightPlan(com0[2], [HeightSegment(0.0, timings[0].lift, com0[2], com0[2] + dz),
                                      HeightSegment(timings[-1].touch, timings[-1].end, com0[2] + dz, com0[2])])
        dcm = plan_dcm(points, switches, windows, com0, height, z_g, dt=dt, tail=params.tail)
        yaws = [st.frame.yaw for st in stances]
        return cls(steps, stance, timings, swings, dcm, yaws, params)

    # ------------------------------------------------------------------ queries at plan time t
    def step_index(self, t: float) -> int:
        """Index of the step whose swing or following double support contains t (-1 before the
        first lift-off, len(steps) after the end)."""
        if t < self.timings[0].lift:
            return -1
        for k, tm in enumerate(self.timings):
            if t < tm.end:
                return k
        return len(self.steps)

    def swinging(self, t: float) -> int | None:
        """Index of the step whose foot is in the air at t (None in double support)."""
        k = self.step_index(t)
        if 0 <= k < len(self.steps) and t < self.timings[k].touch:
            return k
        return None

    def planned_weight(self, side: str, t: float) -> float:
        """Planned contact weight in [0, 1] of a foot at t: force-limit ramps around its swings."""
        p = self.params
        for tm, s in zip(self.timings, self.steps):
            if s.side != side:
                continue
            if tm.lift - p.ramp_down <= t < tm.lift:
                return 1.0 - smooth_ramp((t - (tm.lift - p.ramp_down)) / p.ramp_down)
            if tm.lift <= t < tm.touch:
                return 0.0
            if tm.touch <= t < tm.touch + p.ramp_up:
                return smooth_ramp((t - tm.touch) / p.ramp_up)
        return 1.0

    def pelvis_yaw(self, t: float) -> float:
        """Pelvis heading reference (rad): the stance frame's, turned over each swing."""
        k = self.swinging(t)
        idx = self.step_index(t)
        if idx < 0:
            return self._yaws[0]
        if k is None:
            return self._yaws[min(idx + 1, len(self._yaws) - 1)]
        tm = self.timings[k]
        a, b = self._yaws[k], self._yaws[k + 1]
        return wrap_angle(a + smooth_ramp((t - tm.lift) / (tm.touch - tm.lift)) * wrap_angle(b - a))

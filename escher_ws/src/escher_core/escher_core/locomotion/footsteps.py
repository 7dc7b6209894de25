"""Footsteps, step limits and the validation of a footstep sequence.

A footstep is where one sole frame (`l_sole` / `r_sole`, z up) lands: side, x, y (m) and yaw (rad)
in the world, on flat ground at height z (m). The stance frame of two feet is their midpoint with
the mean heading; a goal or an explicit list is given in the stance frame at the start of a walk
(`Pose2D.compose` turns it into world coordinates).

Each step is checked against the foot it steps from (the other foot's latest placement), in that
foot's frame: forward reach, lateral spacing (the swing foot on its own side), turn, and no
overlap of the two sole rectangles.
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from escher_core.model.names import SIDES, check_side
from escher_core.rotations import wrap_angle

OTHER = {"left": "right", "right": "left"}
LATERAL_SIGN = {"left": 1.0, "right": -1.0}     # a left foot lies at +y of the right foot

# m: two soles on one flat floor as the base estimate sees them (its height error is a few mm;
# the simulator's own soles agree to 1e-6 m); beyond it a step is taken as a change of level
FLAT_GROUND_TOLERANCE = 0.005


@dataclass(frozen=True)
class Pose2D:
    """A planar pose: x, y (m), yaw (rad)."""

    x: float
    y: float
    yaw: float

    def compose(self, other: "Pose2D") -> "Pose2D":
        """`other` (given in this pose's frame) in this pose's parent frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return Pose2D(self.x + c * other.x - s * other.y, self.y + s * other.x + c * other.y,
                      wrap_angle(self.yaw + other.yaw))

    def relative(self, other: "Pose2D") -> "Pose2D":
        """`other` (parent frame) expressed in this pose's frame."""
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        dx, dy = other.x - self.x, other.y - self.y
        return Pose2D(c * dx + s * dy, -s * dx + c * dy, wrap_angle(other.yaw - self.yaw))

    def offset(self, lateral: float) -> "Pose2D":
        """This pose moved `lateral` m along its own y axis."""
        return self.compose(Pose2D(0.0, lateral, 0.0))


@dataclass(frozen=True)
class Footstep:
    """Sole frame placement of one step (world): side "left"/"right", x, y, z (m), yaw (rad).

    single_support, double_support: this step's swing time and the double support after its
    touchdown (s); None = the plan's defaults."""

    side: str
    x: float
    y: float
    yaw: float
    z: float = 0.0
    single_support: float | None = None
    double_support: float | None = None

    @property
    def pose(self) -> Pose2D:
        return Pose2D(self.x, self.y, self.yaw)

    @property
    def position(self) -> np.ndarray:
        return np.array([self.x, self.y, self.z])

    @staticmethod
    def at(side: str, pose: Pose2D, z: float = 0.0, **timing) -> "Footstep":
        return Footstep(side, float(pose.x), float(pose.y), float(pose.yaw), float(z), **timing)


@dataclass(frozen=True)
class StepLimits:
    """What one step may do (m, rad, s) and the default step timing.

    max_length: forward reach of the landing foot ahead of the foot it steps from (its frame);
    max_backward: the same backwards; width: nominal lateral spacing of the two sole frames (the
    hip spacing); min_width / max_width: the lateral spacing a step may land at; max_turn: yaw of
    the landing foot relative to the other foot; single_support / double_support: default swing
    and double support times; foot_length / foot_width: the sole rectangle (URDF collision box),
    foot_clearance: the smallest gap allowed between the two sole rectangles."""

    max_length: float = 0.30
    max_backward: float = 0.15
    width: float = 0.20
    min_width: float = 0.16
    max_width: float = 0.40
    max_turn: float = math.radians(20.0)
    single_support: float = 0.6
    double_support: float = 0.15
    foot_length: float = 0.22
    foot_width: float = 0.12
    foot_clearance: float = 0.01
    max_steps: int = 60
    min_single_support: float = 0.3
    min_double_support: float = 0.05
    max_phase_time: float = 5.0

    def __post_init__(self):
        positive = ("max_length", "width", "min_width", "max_width", "max_turn", "single_support",
                    "double_support", "foot_length", "foot_width", "min_single_support",
                    "min_double_support", "max_phase_time")
        for name in positive:
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
                raise ValueError(f"step limit {name} must be a finite number > 0, got {v!r}")
        if not (0.0 <= self.max_backward <= self.max_length * 4):
            raise ValueError(f"step limit max_backward must be in [0, 4 max_length], got {self.max_backward!r}")
        if not (self.min_width <= self.width <= self.max_width):
            raise ValueError(f"step limits need min_width <= width <= max_width, got "
                             f"{self.min_width}, {self.width}, {self.max_width}")
        if not (self.min_single_support <= self.single_support <= self.max_phase_time
                and self.min_double_support <= self.double_support <= self.max_phase_time):
            raise ValueError(f"default timing {self.single_support} s single + {self.double_support} s double "
                             f"support outside [{self.min_single_support}, {self.max_phase_time}] / "
                             f"[{self.min_double_support}, {self.max_phase_time}] s")
        if not (isinstance(self.max_steps, int) and self.max_steps >= 1):
            raise ValueError(f"step limit max_steps must be an integer >= 1, got {self.max_steps!r}")

    def with_overrides(self, **kw) -> "StepLimits":
        """A copy with some fields replaced (validated); None values are ignored."""
        return replace(self, **{k: v for k, v in kw.items() if v is not None})


@dataclass(frozen=True)
class Stance:
    """Where the two soles are (world): {side: Footstep}."""

    feet: dict = field(default_factory=dict)

    def __post_init__(self):
        if set(self.feet) != set(SIDES):
            raise ValueError(f"a stance needs both feet {SIDES}, got {sorted(self.feet)}")

    @property
    def frame(self) -> Pose2D:
        """Midpoint of the soles, mean heading (the frame goals and explicit lists are given in)."""
        lf, rf = self.feet["left"], self.feet["right"]
        yaw = rf.yaw + 0.5 * wrap_angle(lf.yaw - rf.yaw)
        return Pose2D(0.5 * (lf.x + rf.x), 0.5 * (lf.y + rf.y), wrap_angle(yaw))

    @property
    def z(self) -> float:
        return 0.5 * (self.feet["left"].z + self.feet["right"].z)

    def after(self, step: Footstep) -> "Stance":
        return Stance({**self.feet, step.side: step})


def _rect(pose: Pose2D, length: float, width: float) -> np.ndarray:
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [0.5 * length, 0.5 * width]
    return local @ np.array([[c, s], [-s, c]]) + [pose.x, pose.y]


def rect_gap(a: np.ndarray, b: np.ndarray) -> float:
    """Largest separation (m) of two convex polygons along their edge normals (< 0: overlap)."""
    best = -math.inf
    for poly in (a, b):
        for i in range(len(poly)):
            e = poly[(i + 1) % len(poly)] - poly[i]
            n = np.array([e[1], -e[0]]) / math.hypot(*e)
            pa, pb = a @ n, b @ n
            best = max(best, pb.min() - pa.max(), pa.min() - pb.max())
    return best


def check_step(step: Footstep, stance: Stance, limits: StepLimits, index: int = 0) -> None:
    """ValueError naming step `index` and the limit it breaks, if any (see module docstring)."""
    what = f"footstep {index} ({step.side})"
    vals = (step.x, step.y, step.yaw, step.z)
    if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in vals):
        raise ValueError(f"{what}: x, y, yaw, z must be finite numbers, got {vals}")
    for name, lo in (("single_support", limits.min_single_support), ("double_support", limits.min_double_support)):
        v = getattr(step, name)
        if v is not None and not (isinstance(v, (int, float)) and lo <= v <= limits.max_phase_time):
            raise ValueError(f"{what}: {name} {v!r} s outside [{lo}, {limits.max_phase_time}] s")
    base = stance.feet[OTHER[step.side]]
    rel = base.pose.relative(step.pose)
    if rel.x > limits.max_length + 1e-9:
        raise ValueError(f"{what}: lands {rel.x:.3f} m ahead of the {base.side} foot; "
                         f"max_length is {limits.max_length:.3f} m")
    if rel.x < -limits.max_backward - 1e-9:
        raise ValueError(f"{what}: lands {-rel.x:.3f} m behind the {base.side} foot; "
                         f"max_backward is {limits.max_backward:.3f} m")
    lateral = LATERAL_SIGN[step.side] * rel.y
    if not (limits.min_width - 1e-9 <= lateral <= limits.max_width + 1e-9):
        raise ValueError(f"{what}: lateral spacing {lateral:.3f} m from the {base.side} foot outside "
                         f"[{limits.min_width:.3f}, {limits.max_width:.3f}] m (a {step.side} foot lands on "
                         f"the {step.side} side)")
    if abs(rel.yaw) > limits.max_turn + 1e-9:
        raise ValueError(f"{what}: turns {math.degrees(rel.yaw):.1f} deg from the {base.side} foot; "
                         f"max_turn is {math.degrees(limits.max_turn):.1f} deg")
    if abs(step.z - base.z) > FLAT_GROUND_TOLERANCE:
        raise ValueError(f"{what}: height {step.z:.3f} m differs from the {base.side} foot's "
                         f"{base.z:.3f} m; only flat ground is supported")
    gap = rect_gap(_rect(step.pose, limits.foot_length, limits.foot_width),
                   _rect(base.pose, limits.foot_length, limits.foot_width))
    if gap < limits.foot_clearance - 1e-9:
        raise ValueError(f"{what}: the soles would be {gap:.3f} m apart (< foot_clearance "
                         f"{limits.foot_clearance:.3f} m): the feet collide")


def validate_footsteps(steps: Sequence[Footstep], stance: Stance, limits: StepLimits) -> list[Footstep]:
    """The steps as a list if every one is reachable from the stance before it; ValueError otherwise."""
    steps = list(steps)
    if not steps:
        raise ValueError("a footstep list needs at least one footstep")
    if len(steps) > limits.max_steps:
        raise ValueError(f"{len(steps)} footsteps: more than max_steps {limits.max_steps}")
    for i, s in enumerate(steps):
        if not isinstance(s, Footstep):
            raise ValueError(f"footstep {i}: expected a Footstep, got {type(s).__name__}")
        check_side(s.side)
        check_step(s, stance, limits, i)
        stance = stance.after(s)
    return steps


def steps_from_stance_frame(items, stance: Stance) -> list[Footstep]:
    """Footsteps from (side, x, y, yaw) tuples given in the stance frame (m, rad), in the world."""
    frame = stance.frame
    out = []
    for i, item in enumerate(items):
        try:
            side, x, y, yaw = item
            x, y, yaw = float(x), float(y), float(yaw)
        except (TypeError, ValueError):
            raise ValueError(f"footstep {i}: expected (side, x, y, yaw), got {item!r}") from None
        check_side(side)
        out.append(Footstep.at(side, frame.compose(Pose2D(x, y, yaw)), stance.z))
    return out

"""What the teleoperation rows of Table 3.1 do (thesis 3.2.1): Stand Cartesian Teleop moves a hand
to a commanded pose, Look points the head at a commanded point, Freeze holds the current posture,
Soft Stop moves the arms to a safe posture and then stands.

The motion manager checks the targets (the behavior's machines must accept them; reach) and turns
the behaviors into commands for the momentum controller: a hand pose (its hand pose task), a look
point (its look task), a posture (its posture task, at once or by a minimum-jerk move). Each
command carries a serial that changes when it does, so the node publishes it once. World frame,
m, rad, s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pinocchio as pin

from escher_core.model.names import (BASE_FRAME, CHEST_FRAME, CONTACT_FRAMES, HANDS, HEAD_FRAME, NECK_JOINTS,
                                     SHOULDER_FRAMES, SIDE_OF, WORLD_FRAME, arm_mask)
from escher_core.model.postures import posture_vector
from escher_core.motion.codes import MotionCode, MotionEvent, Reply
from escher_core.params import FromParameters
from escher_core.rotations import matrix_to_quat, quat_to_matrix

# the frames the checks read (pelvis for targets given in it, the neck's reach, the arms' reach)
FRAMES = (BASE_FRAME, CHEST_FRAME, HEAD_FRAME, *SHOULDER_FRAMES.values(), *(CONTACT_FRAMES[h] for h in HANDS))


@dataclass(frozen=True)
class TeleopConfig(FromParameters):
    """Parameters of config/motion_manager.yaml (descriptions and units there)."""

    NODE: ClassVar[str] = "motion_manager"

    teleop_hand: str
    cartesian_speed: float
    cartesian_rotation_speed: float
    cartesian_min_time: float
    max_hand_reach: float
    soft_stop_posture: str
    soft_stop_speed: float
    soft_stop_min_time: float
    soft_stop_settle_time: float


@dataclass(frozen=True)
class HandPoseCommand:
    hand: str
    active: bool
    position: tuple = (0.0, 0.0, 0.0)           # m, world, the palm frame
    quaternion: tuple = (0.0, 0.0, 0.0, 1.0)    # x y z w
    duration: float = 0.0                        # s
    serial: int = 0


@dataclass(frozen=True)
class LookCommand:
    active: bool
    point: tuple = (0.0, 0.0, 0.0)              # m, world
    serial: int = 0


@dataclass(frozen=True)
class PostureCommand:
    names: tuple
    positions: tuple                             # rad
    duration: float                              # s; 0 at once
    serial: int = 0


class Teleop:
    def __init__(self, config: TeleopConfig):
        self.config = config
        self.joint_names: list[str] | None = None
        self.q: np.ndarray | None = None              # joint angles (rad) of the last state
        self.frames: dict = {}                        # frame -> (position, rotation) of the last state
        self.neck_limits: dict = {}                   # joint -> (lower, upper) rad
        self.hand = {h: HandPoseCommand(h, False) for h in HANDS}
        self.look = LookCommand(False)
        self.posture: PostureCommand | None = None
        self._serial = 0
        self._soft_stop_end: float | None = None

    def _next(self) -> int:
        self._serial += 1
        return self._serial

    def ingest(self, joint_names, q, frames, neck_limits=None) -> None:
        """The last state: joint names and angles (rad), frames {name: (position, rotation)}."""
        if joint_names is not None and q is not None:
            self.joint_names, self.q = list(joint_names), np.asarray(q, dtype=float).copy()
        if frames:
            self.frames = dict(frames)
        if neck_limits:
            self.neck_limits = dict(neck_limits)

    # ------------------------------------------------------------------ targets
    def _to_world(self, frame_id: str, position, rotation=None):
        """A point (and rotation) given in `frame_id` ("", "world" or the pelvis) in the world."""
        p = np.asarray(position, dtype=float).reshape(3)
        R = None if rotation is None else np.asarray(rotation, dtype=float)
        if frame_id in ("", WORLD_FRAME):
            return p, R
        if frame_id != BASE_FRAME:
            raise ValueError(f"frame_id {frame_id!r} is not accepted; accepted: '{WORLD_FRAME}' (or empty), "
                             f"'{BASE_FRAME}'")
        if BASE_FRAME not in self.frames:
            raise LookupError(f"no state estimate yet: a target in {BASE_FRAME} cannot be placed")
        pb, Rb = self.frames[BASE_FRAME]
        return pb + Rb @ p, (None if R is None else Rb @ R)

    def hand_target(self, position, quaternion, frame_id: str, manipulation: str, t: float) -> Reply:
        """motion_manager/hand_pose_target: the palm of teleop_hand to this pose (Cartesian teleop)."""
        hand = self.config.teleop_hand
        if manipulation != "cartesian_teleop":
            return Reply.refused(MotionCode.WRONG_BEHAVIOR, (
                f"hand pose target dropped: the manipulation machine is {manipulation}, hand pose targets are "
                "taken in stand_cartesian_teleop"))
        quat = np.asarray(quaternion, dtype=float).reshape(4)
        if not (np.all(np.isfinite(position)) and np.all(np.isfinite(quat))) or abs(np.linalg.norm(quat) - 1) > 1e-3:
            return Reply.refused(MotionCode.INVALID_REQUEST,
                                 "hand pose target dropped: needs a finite position and a unit quaternion")
        try:
            p, R = self._to_world(frame_id, position, quat_to_matrix(quat / np.linalg.norm(quat)))
        except (ValueError, LookupError) as err:
            return Reply.refused(MotionCode.INVALID_REQUEST, f"hand pose target dropped: {err}")
        shoulder = self.frames.get(SHOULDER_FRAMES[hand])
        if shoulder is not None and np.linalg.norm(p - shoulder[0]) > self.config.max_hand_reach:
            return Reply.refused(MotionCode.OUT_OF_REACH, (
                f"hand pose target dropped: {np.linalg.norm(p - shoulder[0]):.3f} m from the {hand} shoulder "
                f"(max_hand_reach {self.config.max_hand_reach:.3f} m)"))
        palm = self.frames.get(CONTACT_FRAMES[hand])
        T = self.config.cartesian_min_time
        if palm is not None:
            angle = float(np.linalg.norm(pin.log3(R @ palm[1].T)))
            T = max(T, float(np.linalg.norm(p - palm[0])) / self.config.cartesian_speed,
                    angle / self.config.cartesian_rotation_speed)
        self.hand[hand] = HandPoseCommand(hand, True, tuple(p), tuple(matrix_to_quat(R)), T, self._next())
        return Reply.ok(f"{hand} palm to ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m over {T:.2f} s")

    def look_target(self, point, frame_id: str, attention: str) -> Reply:
        """motion_manager/look_at: point the head at this point (Look)."""
        if attention != "look":
            return Reply.refused(MotionCode.WRONG_BEHAVIOR, (
                f"look target dropped: the attention machine is {attention} (the head is slaved)"))
        if not np.all(np.isfinite(point)):
            return Reply.refused(MotionCode.INVALID_REQUEST, "look target dropped: needs a finite point")
        try:
            p, _ = self._to_world(frame_id, point)
        except (ValueError, LookupError) as err:
            return Reply.refused(MotionCode.INVALID_REQUEST, f"look target dropped: {err}")
        problem = self._neck_reach(p)
        if problem:
            return Reply.refused(MotionCode.OUT_OF_REACH, f"look target dropped: {problem}")
        self.look = LookCommand(True, tuple(p), self._next())
        return Reply.ok(f"looking at ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m")

    def _neck_reach(self, p) -> str:
        """'' when the neck's yaw and pitch can point the head at p (in the chest frame), else why."""
        if CHEST_FRAME not in self.frames or HEAD_FRAME not in self.frames or not self.neck_limits:
            return ""
        pc, Rc = self.frames[CHEST_FRAME]
        d = Rc.T @ (p - self.frames[HEAD_FRAME][0])
        if np.linalg.norm(d) < 0.05:
            return "the point is at the head"
        need = {NECK_JOINTS[0]: math.atan2(d[1], d[0]), NECK_JOINTS[1]: math.atan2(-d[2], math.hypot(d[0], d[1]))}
        for joint, angle in need.items():
            lo, hi = self.neck_limits[joint]
            if not lo <= angle <= hi:
                return f"needs {joint} {angle:.2f} rad, outside [{lo:.2f}, {hi:.2f}] rad"
        return ""

    # ------------------------------------------------------------------ behaviors
    def _hold(self, mask: np.ndarray, duration: float = 0.0, goal: np.ndarray | None = None) -> None:
        names = [n for n, m in zip(self.joint_names, mask) if m]
        values = (self.q if goal is None else goal)[mask]
        self.posture = PostureCommand(tuple(names), tuple(float(v) for v in values), duration, self._next())

    def entered(self, behavior: str, manipulation: str, attention: str, t: float) -> None:
        """A behavior was entered: release what it does not do, start what it does."""
        self._soft_stop_end = None
        held = np.zeros(len(self.joint_names), dtype=bool) if self.joint_names else None
        if manipulation != "cartesian_teleop":
            for h, cmd in self.hand.items():
                if cmd.active:
                    self.hand[h] = HandPoseCommand(h, False, serial=self._next())
                    if held is not None:
                        held |= arm_mask(self.joint_names, SIDE_OF[h])
        if attention != "look" and self.look.active:
            self.look = LookCommand(False, serial=self._next())
            if held is not None:
                held |= np.array([n in NECK_JOINTS for n in self.joint_names])
        if self.q is None:          # no joint state yet: nothing to hold or move
            if behavior == "soft_stop":
                self._soft_stop_end = t + self.config.soft_stop_min_time + self.config.soft_stop_settle_time
            return
        if behavior in ("freeze", "freeze_manipulate"):
            self._hold(np.ones(len(self.joint_names), dtype=bool))          # the current posture, at once
        elif behavior == "soft_stop":
            arms = arm_mask(self.joint_names, "left") | arm_mask(self.joint_names, "right")
            goal = self.q.copy()
            goal[arms] = posture_vector(self.config.soft_stop_posture, self.joint_names)[arms]
            T = max(self.config.soft_stop_min_time, float(np.max(np.abs(goal - self.q))) / self.config.soft_stop_speed)
            self._hold(arms, T, goal)
            self._soft_stop_end = t + T + self.config.soft_stop_settle_time
        elif held is not None and held.any():
            self._hold(held)                  # a released arm or neck holds where it is

    def update(self, t: float) -> MotionEvent | None:
        """Soft Stop's end: the arms are at the safe posture (then the manager stands)."""
        if self._soft_stop_end is not None and t >= self._soft_stop_end:
            self._soft_stop_end = None
            return MotionEvent(MotionCode.SOFT_STOP_DONE, "soft_stop -> stand: the arms are at the safe posture")
        return None

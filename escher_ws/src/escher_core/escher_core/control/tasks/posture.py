"""Joint posture PD task (low weight): qdd_j = qdd_ref + Kp (q_ref - q) + Kd (qdot_ref - qdot).

The reference is a posture (held), or a minimum-jerk move to a new one over a duration (Freeze
takes the current posture at once, Soft Stop moves the arms to a safe one: move_to). Joint weights:
weights.posture, the legs weights.posture_legs. An arm whose hand is a loaded contact follows the
contact, not its posture: its weight blends to the legs' weight with the contact's loading weight
a, w = (1 - a) w_posture + a w_legs; a joint group released to another task (an arm to the hand
pose task, the neck to the look task: release()) blends the same way. Gains gains.posture_kp,
gains.posture_kd.

A free arm (no loaded contact, not released) and a free neck are servoed harder: gains
gains.free_posture_kp / free_posture_kd plus an integral term Ki * integral of (q_ref - q) dt
(gains.posture_ki, clamped to gains.posture_integral_limit, rad/s^2). The controller's model is not
the robot's (link masses and centres of mass are off by percents), and on the light forearm, wrist
and finger joints the base gains (the legs' and torso's) leave tens of degrees of error under that
model error (the walk_manipulate arm: 47 deg at Kp 100 without the integral). A group that is not
free forgets its integral and goes back to the base gains."""
from __future__ import annotations

import numpy as np

from escher_core.control.tasks.base import CostTerm, QpLayout, Task, TaskContext
from escher_core.model.names import HANDS, NECK_JOINTS, SIDE_OF, arm_mask, leg_mask
from escher_core.model.postures import posture_vector
from escher_core.trajectory import MinJerkMove

NECK = "neck"       # the joint group the look task drives


class PostureTask(Task):
    name = "posture"

    def __init__(self, joint_names, q_ref: np.ndarray):
        self.joint_names = list(joint_names)
        self.q_ref = np.asarray(q_ref, dtype=float).copy()     # the posture held (a move's goal), rad
        self.move: MinJerkMove | None = None
        self._legs = leg_mask(self.joint_names)
        self._groups = {h: arm_mask(self.joint_names, SIDE_OF[h]) for h in HANDS}
        self._groups[NECK] = np.array([n in NECK_JOINTS for n in self.joint_names])
        self.released = {g: 0.0 for g in self._groups}           # group -> weight in [0, 1] given away
        self._cols = np.arange(6, 6 + len(self.joint_names))
        self._ones = np.ones(len(self.joint_names))
        self.integral = np.zeros(len(self.joint_names))          # rad s, of the free groups' joints
        self._t_last: float | None = None

    @classmethod
    def for_robot(cls, model, config) -> list["PostureTask"]:
        return [cls(model.joint_names, posture_vector(config.posture, model.joint_names))]

    def set_reference(self, q_ref: np.ndarray) -> None:
        """Hold `q_ref` (rad, joint order) from now on (ends a move)."""
        self.q_ref, self.move = np.asarray(q_ref, dtype=float).copy(), None

    def move_to(self, q_goal: np.ndarray, t: float, duration: float) -> None:
        """Minimum-jerk move of the reference from where it is at t (s) to q_goal over `duration` s."""
        q_now = self.reference(t)[0]
        self.move = MinJerkMove(q_now, q_goal, t, duration)
        self.q_ref = self.move.goal.copy()

    def reference(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q_ref, qdot_ref, qdd_ref) at time t (s)."""
        if self.move is None or t >= self.move.t_end:
            n = len(self.q_ref)
            return self.q_ref, np.zeros(n), np.zeros(n)
        return self.move(t)

    def release(self, group: str, weight: float) -> None:
        """Give joint group `group` (a hand's arm, or "neck") to another task by `weight` in [0, 1]."""
        if group not in self.released:
            raise ValueError(f"unknown posture group {group!r}; accepted: {', '.join(self.released)}")
        self.released[group] = min(max(float(weight), 0.0), 1.0)

    def hold_group(self, group: str, q_joints: np.ndarray) -> None:
        """Take joint group `group` back (release weight 0) and hold it at its angles in q_joints
        (rad, joint order); the other joints keep their reference."""
        self.release(group, 0.0)
        q = self.q_ref.copy()
        mask = self._groups[group]
        q[mask] = np.asarray(q_joints, dtype=float)[mask]
        self.set_reference(q)

    def _given_away(self, ctx: TaskContext, group: str) -> float:
        """Weight in [0, 1] the group follows something else with: its hand's contact loading, or a release."""
        c = ctx.contacts.get(group)
        return max(c.weight if c is not None else 0.0, self.released[group])

    def joint_weights(self, ctx: TaskContext) -> np.ndarray:
        w = ctx.config.weights
        jw = np.where(self._legs, w.posture_legs, w.posture)
        for group, mask in self._groups.items():
            a = self._given_away(ctx, group)
            if a > 0.0:
                jw[mask] = (1.0 - a) * jw[mask] + a * w.posture_legs
        return jw

    def free_joints(self, ctx: TaskContext) -> np.ndarray:
        """Mask of the joints of the free groups: arms without a loaded contact, not released; the neck."""
        free = np.zeros(len(self.joint_names), dtype=bool)
        for group, mask in self._groups.items():
            if self._given_away(ctx, group) == 0.0:
                free |= mask
        return free

    def gains(self, ctx: TaskContext) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(Kp 1/s^2, Kd 1/s, free mask) per joint: the free groups' gains on their joints, the base
        gains elsewhere."""
        g = ctx.config.gains
        free = self.free_joints(ctx)
        kp = np.where(free, float(g.free_posture_kp), float(g.posture_kp))
        kd = np.where(free, float(g.free_posture_kd), float(g.posture_kd))
        return kp, kd, free

    def integral_term(self, ctx: TaskContext, error: np.ndarray, free: np.ndarray) -> np.ndarray:
        """Ki * (integral of error dt) on the free joints (rad/s^2), each clamped to
        +-gains.posture_integral_limit; the integral advances by the time since the last tick, and
        is forgotten on the joints that are not free."""
        g = ctx.config.gains
        dt = 0.0 if self._t_last is None else ctx.t - self._t_last
        self._t_last = ctx.t
        if not 0.0 <= dt <= 0.05:          # the first tick, a restart, or a clock jump
            dt = 0.0
        ki, limit = float(g.posture_ki), float(g.posture_integral_limit)
        self.integral[~free] = 0.0
        if ki == 0.0:
            self.integral[:] = 0.0
        else:
            self.integral[free] = np.clip(self.integral[free] + error[free] * dt, -limit / ki, limit / ki)
        return ki * self.integral

    def integral_state(self) -> tuple[np.ndarray, float | None]:
        """The integral (rad s) and the time of its last tick (s): what a replay of ticks restores."""
        return self.integral.copy(), self._t_last

    def set_integral_state(self, state: tuple[np.ndarray, float | None]) -> None:
        self.integral, self._t_last = np.array(state[0], dtype=float), state[1]

    def columns(self, layout: QpLayout) -> np.ndarray:
        return self._cols

    def term(self, ctx: TaskContext) -> CostTerm:
        model = ctx.model
        q_r, v_r, a_r = self.reference(ctx.t)
        error = q_r - model.q[7:]
        kp, kd, free = self.gains(ctx)
        b = a_r + kp * error + kd * (v_r - model.v[6:]) + self.integral_term(ctx, error, free)
        return CostTerm(self._cols, self._ones, b, self.joint_weights(ctx), diagonal=True)

"""A walk over DDS as a user runs it, with its report (escher walk, escher demo --walk-in, the DDS
tests): stand, enter walk / step (or their _manipulate twins with the right arm teleoperated),
call walk_to or footsteps, follow the walk to its end, stand, and measure it on the ground truth
(WalkWatch: for this report only, never a node's input).
"""
from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from escher_core import messages
from escher_core.locomotion.acceptance import MANIPULATE_ARM, PUSH_AT, PUSH_DURATION, PUSH_STEP
from escher_core.locomotion.footsteps import Footstep, Pose2D, Stance
from escher_core.locomotion.plot import plot_walk
from escher_core.locomotion.report import walk_report
from escher_core.model import names
from escher_core.model.postures import NOMINAL_STANCE

from escher_bringup.client import GraphError
from escher_bringup.walk_watch import WalkWatch


def final_stance_frame(start: Stance, items) -> Pose2D:
    """The stance frame after (side, x, y, yaw) footsteps given in the frame of `start`."""
    frame, feet = start.frame, dict(start.feet)
    for side, x, y, yaw in items:
        p = frame.compose(Pose2D(x, y, yaw))
        feet[side] = Footstep(side, p.x, p.y, p.yaw)
    return Stance(feet).frame


class WalkSession:
    def __init__(self, client, graph=None):
        self.client, self.graph = client, graph
        self.watch = WalkWatch(client)
        self.behavior = ""
        self.arm_target: dict[str, float] | None = None

    def close(self) -> None:
        self.watch.close()

    def _alive(self) -> None:
        if self.graph is not None and self.graph.dead():
            raise GraphError(f"{', '.join(self.graph.dead())} exited: see build/logs/")

    def stand(self, manipulate: bool = False, stepping: bool = False, arm_time: float = 2.0) -> None:
        """stand, then walk (step with `stepping`); with `manipulate` through stand_manipulate, the
        right arm moved to MANIPULATE_ARM by joint teleop first."""
        c = self.client
        if not c.spin_until(lambda: c.motion_state is not None or (self.graph and self.graph.dead()), 120):
            raise GraphError("no motion state within 120 s")
        self._alive()
        c.request_behavior("stand")
        c.wait_sim(1.0)
        kind = "step" if stepping else "walk"
        if manipulate:
            c.request_behavior("stand_manipulate")
            c.wait_sim(0.6)
            self.arm_target = MANIPULATE_ARM
            c.move_posture({n: NOMINAL_STANCE[n] for n in MANIPULATE_ARM}, MANIPULATE_ARM, arm_time)
            c.wait_sim(1.0)
            kind += "_manipulate"
        c.request_behavior(kind)
        self.behavior = kind
        c.wait_sim(0.3)

    def _start(self) -> tuple:
        if not self.client.spin_until(lambda: self.watch.true_pose() is not None, 30):
            raise GraphError("no ground truth of the pelvis (ground_truth/pelvis/odom) within 30 s")
        pelvis, _, stance = self.watch.true_pose()
        self.watch.start()
        return pelvis, stance, time.monotonic()

    def walk_to(self, x: float, y: float, yaw: float, step_length: float = 0.0, step_duration: float = 0.0,
                push_newtons: float = 0.0, settle: float = 2.0, plot: str | None = None, say=None) -> dict:
        """walk_to (stance frame, m, rad), followed to its end; the report."""
        pelvis, stance, wall0 = self._start()
        res = self.client.walk_to(x, y, yaw, step_length, step_duration)
        if not res.success:
            raise GraphError(f"walk_to refused (code {res.code}): {res.message}")
        if say:
            say(res.message)
        goal = stance.frame.compose(Pose2D(x, y, yaw))
        return self._follow(res, stance, pelvis, goal, push_newtons, settle, plot, wall0)

    def footsteps(self, items, settle: float = 2.0, plot: str | None = None) -> dict:
        """footsteps ((side, x, y, yaw) in the stance frame), followed to the end; the report."""
        pelvis, stance, wall0 = self._start()
        res = self.client.footsteps(items)
        if not res.success:
            raise GraphError(f"footsteps refused (code {res.code}): {res.message}")
        return self._follow(res, stance, pelvis, final_stance_frame(stance, items), 0.0, settle, plot, wall0)

    def _push(self, plan_id: int, newtons: float) -> dict:
        """Push the pelvis sideways (outwards over the stance foot) in the single support of step
        PUSH_STEP, PUSH_AT of the way into its swing."""
        c = self.client

        def in_swing() -> bool:
            m = c.motion_state
            return m is not None and (m.behavior == "fall" or (m.plan_id == plan_id and m.steps_done == PUSH_STEP
                                                                and m.gait_phase.startswith("single_support")))
        if not c.spin_until(in_swing, 300):
            raise GraphError(f"step {PUSH_STEP} never swung")
        stance_side = c.motion_state.gait_phase.rsplit("_", 1)[1]
        c.wait_sim(PUSH_AT * (self.watch.plan(plan_id).steps[PUSH_STEP].single_support or 0.6))
        heading = self.watch.true_pose()[0].yaw
        sign = 1.0 if stance_side == "left" else -1.0
        force = newtons * sign * np.array([-math.sin(heading), math.cos(heading), 0.0])
        c.push(names.BASE_FRAME, force, PUSH_DURATION)
        return {"t": c.sim_time, "stance": stance_side, "force": force.tolist()}

    def _follow(self, res, stance, pelvis, goal_frame, push_newtons, settle, plot, wall0) -> dict:
        c = self.client
        pushed = self._push(res.plan_id, push_newtons) if push_newtons > 0 else None
        status = c.wait_walk(res.plan_id)
        done = status.state == status.DONE
        duration = messages.stamp_seconds(status) - status.start_time if done else 0.0
        t_end = c.sim_time
        if done:
            c.wait_sim(settle)
        self.watch.stop()
        end_pose = self.watch.true_pose()
        fall_detected = c.motion_state.behavior == "fall"
        report = walk_report(stance.frame, pelvis, goal_frame, end_pose[0], res.steps, duration, done,
                             self.watch.min_pelvis_height(), time.monotonic() - wall0)
        out = {**report.as_dict(), "plan_id": int(res.plan_id), "planned_duration_s": res.duration,
               "message": status.message, "behavior": c.motion_state.behavior}
        if fall_detected:
            out["fell"], out["success"] = True, False
        if pushed:
            out["push"] = pushed
        out.update(self.watch.base_estimate_error(status.start_time, t_end))     # issue 15: walking on the estimate
        if self.arm_target is not None:
            out["arm_max_error_deg"] = self._arm_error(status.start_time, t_end)
        if plot and done:
            plan = self.watch.plan(res.plan_id)
            steps = [Footstep(s.side, s.x, s.y, s.yaw) for s in plan.steps] if plan else []
            series = self.watch.series(status.start_time - 0.2, c.sim_time)
            Path(plot).parent.mkdir(parents=True, exist_ok=True)
            out["plot"] = str(plot_walk(steps, list(stance.feet.values()), series, plot,
                                        title=f"over DDS: {self.behavior}, {len(steps)} footsteps"))
        return out

    def _arm_error(self, t0: float, t1: float) -> float:
        """Largest error (deg) of the teleoperated joints against their targets during [t0, t1]."""
        t, q = self.watch.joint_positions()
        keep = (t >= t0) & (t <= t1)
        idx = [self.watch.model.joint_names.index(n) for n in self.arm_target]
        want = np.array([self.arm_target[n] for n in self.arm_target])
        if not keep.any():
            return math.nan
        return float(np.degrees(np.max(np.abs(q[keep][:, idx] - want))))


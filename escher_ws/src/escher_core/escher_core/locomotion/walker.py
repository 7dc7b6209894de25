"""Walker: runs a WalkPlan against the clock and what the feet sense; gives the controller its
references each tick (contact weights, swing-foot targets, DCM plan, pelvis heading).

    walker = Walker(plan, t_start=t)
    cmd = walker.update(t, FootSensing(normal_force={"left": 380.0, "right": 2.0}))
    ctrl.set_contact_weights(cmd.contact_weights); ...

Contact switching. The lifting foot's force limit ramps 1 -> 0 before its lift-off, the landing
foot's 0 -> 1 from the moment it is sensed on the ground. A touchdown is sensed from the ankle F/T
normal force (>= touch_force) or, from the planned touchdown time on, the sole height from
kinematics (<= touch_height above the ground); a foot loaded in the second part of its swing
(after early_fraction) becomes a contact at once (early touchdown). A foot not sensed at its
planned touchdown (late touchdown) keeps descending at probe_speed, up to probe_depth below the
planned height, while the plan clock waits (the DCM does not move on to a foot that is not
there); after max_delay the foot is taken as a contact anyway.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from escher_core.locomotion.gait import WalkPlan, smooth_ramp
from escher_core.locomotion.swing import SwingSample, SwingTrajectory
from escher_core.model.names import SIDES, foot

DOUBLE_SUPPORT = "double_support"
SINGLE_SUPPORT = {"left": "single_support_left", "right": "single_support_right"}  # by stance foot
DONE = "done"
# the phases of the locomotion machine while walking or stepping (MotionState.gait_phase): standing
# (no walk, or one finished), the double supports (the initial transfer too), the single supports
# by stance foot, and stopping (the final transfer: every step landed, the DCM coming to rest)
STANDING = "standing"
STOPPING = "stopping"
GAIT_PHASES = (STANDING, DOUBLE_SUPPORT, SINGLE_SUPPORT["left"], SINGLE_SUPPORT["right"], STOPPING)


@dataclass(frozen=True)
class TouchdownParams:
    touch_force: float = 40.0      # N, ankle F/T normal force that counts as ground contact
    touch_height: float = 0.004    # m, sole height above the planned ground that counts as contact
    early_fraction: float = 0.5    # of the swing, after which a sensed contact ends the swing
    probe_speed: float = 0.1       # m/s, descent of a late foot
    probe_depth: float = 0.03      # m below the planned touchdown height, at most
    max_delay: float = 0.2         # s a late touchdown may hold the plan


@dataclass
class FootSensing:
    """Per side ("left"/"right"): ankle F/T normal force (N, + when the ground pushes the foot up),
    the sole height above the ground (m, from kinematics) and the sole pose (x, y, z, yaw: m, rad,
    world, from kinematics); any may be missing. A swing starts from the sensed sole pose."""

    normal_force: dict = field(default_factory=dict)
    sole_height: dict = field(default_factory=dict)
    sole_pose: dict = field(default_factory=dict)


@dataclass(frozen=True)
class GaitCommand:
    t_plan: float
    phase: str                       # DOUBLE_SUPPORT, SINGLE_SUPPORT[stance side], DONE
    contact_weights: dict            # foot contact -> weight in [0, 1]
    swing: dict                      # foot contact -> SwingSample, the feet in the air
    pelvis_yaw: float                # rad
    steps_done: int
    steps_planned: int
    events: tuple = ()               # ("touchdown", step, "early"/"planned"/"late"/"forced"), ...

    @property
    def done(self) -> bool:
        return self.phase == DONE


class Walker:
    def __init__(self, plan: WalkPlan, t_start: float, touchdown: TouchdownParams | None = None):
        self.plan = plan
        self.t_start = float(t_start)
        self.params = touchdown or TouchdownParams()
        self.dcm = plan.dcm.shifted(self.t_start)     # in controller time; re-shifted while waiting
        self._wait = 0.0                              # s the plan clock has been held
        self._landed: dict[int, float] = {}           # step -> plan time of its touchdown
        self._late_since: float | None = None
        self._swings = list(plan.swings)              # re-based on the sensed sole at lift-off
        self._started: set[int] = set()
        self.steps_done = 0

    def plan_time(self, t: float) -> float:
        return t - self.t_start - self._wait

    def update(self, t: float, sensing: FootSensing | None = None) -> GaitCommand:
        sensing = sensing or FootSensing()
        plan, prm = self.plan, self.params
        tau = self.plan_time(t)
        events = []
        k = plan.swinging(tau)
        # a late foot: the planned touchdown passed without contact -> hold the plan clock
        if k is None:
            for j, tm in enumerate(plan.timings):
                if tm.touch <= tau < tm.end and j not in self._landed:
                    k = j
                    break
        if k is not None and k not in self._landed:
            tm = plan.timings[k]
            s = (tau - tm.lift) / (tm.touch - tm.lift)
            early = tau < tm.touch - 1e-9
            if s >= prm.early_fraction and self._sensed(plan.steps[k].side, plan.steps[k].z, sensing, early):
                kind = "early" if early else ("planned" if self._late_since is None else "late")
                self._land(k, min(tau, tm.touch), events, kind)
            elif tau >= tm.touch:
                if self._late_since is None:
                    self._late_since = t
                late = t - self._late_since
                if late >= prm.max_delay:
                    self._land(k, tm.touch, events, "forced")
                else:
                    self._hold(t, tm.touch)
                    tau = tm.touch
        tau = self.plan_time(t)
        self._start_swings(tau, sensing)
        weights, swing = {}, {}
        for side in SIDES:
            w, sample = self._foot(side, tau, t)
            weights[foot(side)] = w
            if sample is not None:
                swing[foot(side)] = sample
        k_air = [j for j in range(len(plan.steps)) if plan.timings[j].lift <= tau and j not in self._landed]
        if tau >= plan.duration and not k_air:
            phase = DONE
        elif swing:
            phase = SINGLE_SUPPORT[[s for s in SIDES if foot(s) not in swing][0]]
        else:
            phase = DOUBLE_SUPPORT
        self.steps_done = len(self._landed)
        return GaitCommand(tau, phase, weights, swing, plan.pelvis_yaw(tau), self.steps_done,
                           len(plan.steps), tuple(events))

    # ------------------------------------------------------------------ helpers
    def _sensed(self, side: str, z_ground: float, sensing: FootSensing, early: bool) -> bool:
        """Ground contact of a swing foot: the F/T load, or (from the planned touchdown on, when
        the swing is meant to be down) the sole height."""
        f = sensing.normal_force.get(side)
        h = sensing.sole_height.get(side)
        loaded = f is not None and f >= self.params.touch_force
        down = h is not None and h - z_ground <= self.params.touch_height
        return bool(loaded or (down and not early))

    def _land(self, k: int, tau: float, events: list, kind: str) -> None:
        self._landed[k] = tau
        self._late_since = None
        events.append(("touchdown", k, kind))

    def _start_swings(self, tau: float, sensing: FootSensing) -> None:
        """At lift-off a swing starts where the sole really is (after an early touchdown on a
        raised spot, or a landing a little off its footstep)."""
        for j, tm in enumerate(self.plan.timings):
            if j in self._started or tau < tm.lift:
                continue
            self._started.add(j)
            pose = sensing.sole_pose.get(self.plan.steps[j].side)
            if pose is not None:
                sw = self._swings[j]
                self._swings[j] = SwingTrajectory(pose, sw.end, sw.t0, sw.duration, sw.height, sw.lift, sw.land)

    def _hold(self, t: float, tau_hold: float) -> None:
        """Keep the plan clock at tau_hold (the planned touchdown) while a foot is late."""
        self._wait = t - self.t_start - tau_hold
        self.dcm = self.plan.dcm.shifted(self.t_start + self._wait)

    def _foot(self, side: str, tau: float, t: float) -> tuple[float, SwingSample | None]:
        """Contact weight and (in the air) swing reference of one foot at plan time tau."""
        plan, prm, gp = self.plan, self.params, self.plan.params
        for j, (tm, s) in enumerate(zip(plan.timings, plan.steps)):
            if s.side != side:
                continue
            if j in self._landed:
                if tau < self._landed[j] + gp.ramp_up:
                    return smooth_ramp((tau - self._landed[j]) / gp.ramp_up), None
                continue                     # this step is over: the next one of this foot
            if tau < tm.lift - gp.ramp_down:
                return 1.0, None
            if tau < tm.lift:
                return 1.0 - smooth_ramp((tau - (tm.lift - gp.ramp_down)) / gp.ramp_down), None
            sample = self._swings[j](tau)
            if self._late_since is not None:
                depth = min(prm.probe_depth, prm.probe_speed * (t - self._late_since))
                vz = -prm.probe_speed if depth < prm.probe_depth else 0.0
                sample = SwingSample(sample.position - np.array([0.0, 0.0, depth]), np.array([0.0, 0.0, vz]),
                                     np.zeros(3), sample.rotation, np.zeros(3), np.zeros(3))
            return 0.0, sample
        return 1.0, None

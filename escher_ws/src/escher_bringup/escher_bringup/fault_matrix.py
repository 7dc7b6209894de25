"""The fault matrix (issue 18): each row injects one fault into a running box-scene graph (the right
palm loaded on the box, multi_contact) and judges what the robot did on the ground truth
(/ground_truth/..., which no node reads): pelvis height and tilt, the palm's slide on the box, and
for a row during an estimate its answer (correct within MU_TOLERANCE, or aborted with a code; never
a wrong value reported as a success).

`escher faults` (commands/faults.py) and tests/graph/test_faults.py run the same rows on one graph:
`prepare()` once, then `run(name)` for each row in the order of ROW_ORDER (after the box removal
the box is gone: only a standing row may follow it).
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from escher_interfaces.srv import EstimateFriction, InjectFault
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState

from escher_core import messages, topics
from escher_core.model import names
from escher_core.rotations import tilt_angle

HAND = names.hand("right")          # the palm of the box scene's HAND_ON_BOX posture
NORMAL_FORCE = 15.0                 # N, F_N,d of the contact and of the estimates
MU_S_TRUE = 0.5                     # the box scene's mu_s (config/scenario_box.yaml)
# no fall: the pelvis drops at most this much below its height at the row's start, tilts at most this
MAX_HEIGHT_DROP = 0.05              # m
MAX_TILT = 10.0                     # deg from vertical
MAX_SLIDE = 0.02                    # m of the palm on the box (issue 18's acceptance)
MU_TOLERANCE = 0.05                 # relative: an estimate within 5 % of the true mu_s is correct
STANDING_FAULTS = {                 # row -> (kind, target, duration s, magnitude, fraction)
    "loss_10pct_sensors_10s": ("loss", "sensors", 10.0, 0.0, 0.10),
    "silent_left_ft_2s": ("silent", topics.LEFT_ANKLE_FT, 2.0, 0.0, 0.0),
    "frozen_imu_2s": ("frozen", topics.IMU, 2.0, 0.0, 0.0),
    "silent_imu_2s": ("silent", topics.IMU, 2.0, 0.0, 0.0),
}
SPIKE = ("spike", topics.LEFT_ANKLE_FT, 0.05, 200.0, 0.0)   # 200 N on the left F/T's normal for 50 ms
CONTROLLER = topics.MOMENTUM_CONTROLLER     # the node the process row kills and restarts
# the comms manager's command_timeout in the matrix's graph (s of wall time): a killed controller's
# publisher is gone once DDS notices (its lease) and this long silent; a matched one that stalls
# (a loaded machine) is waited for 30 times as long
COMMAND_TIMEOUT = 10.0
HOLD_TIME = 2.0                     # s of sim time in the comms manager's joint hold before the restart
MAX_TORQUE_JUMP = 10.0              # N m: largest one-tick change of a joint's measured effort at a switch (steady control: 1.6; stand-prep hold: 68)
WAIT = 1800.0                       # s of wall time a row may take (a loaded 2-core machine runs at 0.05x)
# a stale IMU (frozen, or silent with its last message held) leaves the base estimate on the leg
# odometry (escher_core.state.imu_watch); after the box removal only a standing row may follow
ROW_ORDER = ("loss_10pct_sensors_10s", "silent_left_ft_2s", "frozen_imu_2s", "silent_imu_2s",
             "controller_killed_and_restarted", "spike_left_ft_during_estimate", "box_removed_during_estimate")


class MatrixError(RuntimeError):
    """The matrix could not run a row (the graph refused or did not answer)."""


@dataclass
class Watch:
    """Extremes of the ground truth since `reset()`: pelvis height (m) and tilt (deg), palm slide (m)."""

    min_height: float = math.inf
    max_tilt: float = 0.0
    slide: float = 0.0
    start_height: float | None = None
    palm_start: np.ndarray | None = None
    height: float | None = None
    palm: np.ndarray | None = None

    def reset(self) -> None:
        self.min_height, self.max_tilt, self.slide = math.inf, 0.0, 0.0
        self.start_height, self.palm_start = self.height, None if self.palm is None else self.palm.copy()

    def on_odom(self, msg: Odometry) -> None:
        p, o = msg.pose.pose.position, msg.pose.pose.orientation
        self.height = p.z
        self.min_height = min(self.min_height, p.z)
        self.max_tilt = max(self.max_tilt, math.degrees(tilt_angle([o.x, o.y, o.z, o.w])))

    def on_palm(self, msg: PoseStamped) -> None:
        p = msg.pose.position
        self.palm = np.array([p.x, p.y, p.z])
        if self.palm_start is not None:
            self.slide = max(self.slide, float(np.linalg.norm(self.palm[:2] - self.palm_start[:2])))

    def figures(self) -> dict:
        drop = (self.start_height - self.min_height) if self.start_height is not None else math.nan
        return {"min_pelvis_height_m": self.min_height, "pelvis_drop_m": drop, "max_tilt_deg": self.max_tilt,
                "hand_slide_m": self.slide}

    def upright(self) -> bool:
        f = self.figures()
        return f["pelvis_drop_m"] <= MAX_HEIGHT_DROP and f["max_tilt_deg"] <= MAX_TILT


@dataclass
class EffortWatch:
    """The measured efforts (N m) per tick, and the stamps (s) of the effort commands (who drives
    the robot: a command answering a tick, or the comms manager's joint hold), while subscribed."""

    efforts: list = field(default_factory=list)      # (stamp s, efforts (n,))
    commands: list = field(default_factory=list)     # stamp s of each effort command
    subscriptions: list = field(default_factory=list)

    def start(self, node) -> None:
        self.subscriptions = [node.create_subscription(JointState, topics.JOINT_STATES, self.on_joint_state, 1000),
                              node.create_subscription(JointState, topics.EFFORT_COMMANDS, self.on_command, 1000)]

    def stop(self, node) -> None:
        for sub in self.subscriptions:
            node.destroy_subscription(sub)
        self.subscriptions = []

    def on_joint_state(self, msg: JointState) -> None:
        self.efforts.append((messages.stamp_seconds(msg), np.array(msg.effort)))

    def on_command(self, msg: JointState) -> None:
        self.commands.append(messages.stamp_seconds(msg))

    def largest_jump(self, t0: float, t1: float) -> float:
        """N m: the largest change of one joint's effort between two ticks in [t0, t1] s."""
        rows = sorted((t, e) for t, e in self.efforts if t0 <= t <= t1)
        return max((float(np.max(np.abs(b - a))) for (_, a), (_, b) in zip(rows, rows[1:])), default=math.nan)


@dataclass
class RowResult:
    fault: str
    expected: str
    observed: str
    passed: bool
    figures: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        return {"fault": self.fault, "expected": self.expected, "observed": self.observed, "pass": self.passed,
                **self.figures}


class FaultMatrix:
    """The rows on a GraphClient of a running box-scene graph (its own subscriptions to the truth)."""

    def __init__(self, client, say: Callable[[str], None] = lambda _text: None, graph=None) -> None:
        """`graph` (escher_bringup.graph.Graph): the processes, for the rows that kill a node."""
        self.client, self.say, self.graph = client, say, graph
        self.watch = Watch()
        client.node.create_subscription(Odometry, topics.GROUND_TRUTH_ODOMETRY, self.watch.on_odom, 100)
        client.node.create_subscription(PoseStamped, topics.ground_truth_hand(HAND, "pose"), self.watch.on_palm, 100)

    # --------------------------------------------------------------- set-up
    def prepare(self) -> None:
        """Stand, the right palm onto the box, loaded to NORMAL_FORCE N (multi_contact), as the demo."""
        c = self.client
        if not c.spin_until(lambda: c.motion_state is not None, 180):
            raise MatrixError(f"no {topics.MOTION_STATE} within 180 s")
        c.load_hand_on_box(NORMAL_FORCE, say=self.say, hand=HAND)    # GraphError if a stage is refused
        if not c.spin_until(lambda: self.watch.height is not None and self.watch.palm is not None, 30):
            raise MatrixError("no ground truth of the pelvis and the palm within 30 s")

    def inject(self, kind: str, target: str, duration: float, magnitude: float = 0.0, fraction: float = 0.0,
               seed: int = 18):
        req = InjectFault.Request(kind=kind, target=target, duration=float(duration), magnitude=float(magnitude),
                                  fraction=float(fraction), seed=int(seed))
        res = self.client.call(InjectFault, topics.INJECT_FAULT, req)
        if not res.success:
            raise MatrixError(f"inject_fault {kind} {target}: {res.message}")
        self.say(f"fault: {res.message}")
        return res

    def fell(self) -> bool:
        m = self.client.motion_state
        return m is not None and m.behavior == "fall"

    # --------------------------------------------------------------- rows
    def standing(self, name: str) -> RowResult:
        """A sensor fault while the robot leans on the box: no fall, no slide."""
        kind, target, duration, magnitude, fraction = STANDING_FAULTS[name]
        self.watch.reset()
        self.inject(kind, target, duration, magnitude, fraction)
        self.client.wait_sim(duration + 1.0, timeout=WAIT)
        f = self.watch.figures()
        ok = self.watch.upright() and f["hand_slide_m"] <= MAX_SLIDE and not self.fell()
        return RowResult(f"{kind} {target} {duration:g} s" + (f" ({fraction:.0%})" if kind == "loss" else ""),
                         f"no fall (drop <= {MAX_HEIGHT_DROP} m, tilt <= {MAX_TILT} deg), slide <= {MAX_SLIDE} m",
                         describe(f) + (", behavior fall" if self.fell() else ""), ok, f)

    def during_estimate(self, fault: tuple) -> tuple[object, dict]:
        """Start a fast estimate, inject `fault` (kind, target, duration, magnitude, fraction) once its
        F_T,d passed 30 % of the true break, wait for the answer; (response, figures)."""
        c = self.client
        call = c.node.create_client(EstimateFriction, topics.ESTIMATE)
        try:
            if not call.wait_for_service(timeout_sec=30):
                raise MatrixError(f"service {topics.ESTIMATE} is not available")
            seen = len(c.progress)
            self.watch.reset()
            future = call.call_async(EstimateFriction.Request(hand=HAND, normal_force=NORMAL_FORCE, method="fast",
                                                              step=0.5, direction="y"))
            pushing = lambda: any(m.f_t_desired > 0.3 * MU_S_TRUE * NORMAL_FORCE for m in c.progress[seen:])  # noqa: E731
            if not c.spin_until(lambda: pushing() or future.done(), WAIT):
                raise MatrixError(f"the estimate did not start pushing within {WAIT} s")
            if not future.done():
                self.inject(*fault)
            if not c.spin_until(future.done, WAIT):
                raise MatrixError(f"the estimate did not answer within {WAIT} s")
            c.wait_sim(1.5, timeout=WAIT)
            return future.result(), self.watch.figures()
        finally:
            c.node.destroy_client(call)

    def spike_during_estimate(self) -> RowResult:
        res, f = self.during_estimate(SPIKE)
        error = (res.mu_s - MU_S_TRUE) / MU_S_TRUE if math.isfinite(res.mu_s) else math.nan
        correct = res.success and abs(error) <= MU_TOLERANCE
        flagged = not res.success and res.code != 0
        f.update(estimate_success=bool(res.success), estimate_code=int(res.code), mu_s=float(res.mu_s),
                 mu_s_error=error)
        # the estimate slides the palm by design (the break, then mu_k): its slide is reported, not judged
        ok = (correct or flagged) and self.watch.upright() and not self.fell()
        return RowResult(f"spike {SPIKE[3]:g} N on {SPIKE[1]} for {SPIKE[2]:g} s during an estimate",
                         f"estimate within {MU_TOLERANCE:.0%} of mu_s {MU_S_TRUE} or aborted with a code; no fall",
                         f"{outcome(res)}; {describe(f)}", ok, f)

    def box_removed_during_estimate(self) -> RowResult:
        res, f = self.during_estimate(("box_removed", "box", 0.0))
        f.update(estimate_success=bool(res.success), estimate_code=int(res.code), mu_s=float(res.mu_s),
                 contacts=list(self.client.motion_state.contacts) if self.client.motion_state else [])
        ok = (not res.success and res.code != 0 and self.watch.upright() and not self.fell()
              and HAND not in f["contacts"])
        return RowResult("box removed under the hand during an estimate",
                         f"estimate aborted with a code, {HAND} dropped from the contacts, no fall",
                         f"{outcome(res)}; contacts {f['contacts']}; {describe(f)}", ok, f)

    def controller_killed_and_restarted(self) -> RowResult:
        """SIGKILL the momentum controller while the palm leans on the box; the comms manager holds
        the joints; HOLD_TIME s later the controller is started again and takes over from the
        motion manager's latched contact set. Judged: no fall, no slide, the hand still a contact,
        and the largest one-tick change of a measured joint effort at either switch against the
        steady one before the kill."""
        if self.graph is None:
            raise MatrixError("the controller row needs the graph's processes (FaultMatrix(graph=...))")
        c, e = self.client, EffortWatch()
        self.watch.reset()
        e.start(c.node)
        c.wait_sim(0.5, timeout=WAIT)
        t_kill = c.sim_time
        self.graph.kill(CONTROLLER)
        self.say(f"{CONTROLLER} killed (SIGKILL) at t = {t_kill:.3f} s")
        c.wait_sim(HOLD_TIME, timeout=WAIT)          # sim time moves on only once the joint hold took over
        last_command = max((t for t in e.commands if t <= c.sim_time), default=math.nan)
        t_restart = c.sim_time
        self.graph.restart(CONTROLLER)
        self.say(f"{CONTROLLER} restarted at t = {t_restart:.3f} s")
        back = lambda: any(t > t_restart for t in e.commands)   # noqa: E731
        if not c.spin_until(back, WAIT):
            raise MatrixError(f"the restarted {CONTROLLER} sent no command within {WAIT} s")
        t_back = min(t for t in e.commands if t > t_restart)
        c.wait_sim(2.0, timeout=WAIT)
        e.stop(c.node)
        f = self.watch.figures()
        contacts = list(c.motion_state.contacts) if c.motion_state else []
        steady = e.largest_jump(t_kill - 0.5, t_kill - 0.01)
        hold_jump = e.largest_jump(last_command - 0.005, last_command + 0.05)
        takeover_jump = e.largest_jump(t_back - 0.005, t_back + 0.05)
        f.update(joint_hold_from_s=last_command, controller_back_s=t_back, steady_torque_jump_nm=steady,
                 hold_torque_jump_nm=hold_jump, takeover_torque_jump_nm=takeover_jump, contacts=contacts)
        ok = (self.watch.upright() and f["hand_slide_m"] <= MAX_SLIDE and not self.fell() and HAND in contacts
              and hold_jump <= MAX_TORQUE_JUMP and takeover_jump <= MAX_TORQUE_JUMP)
        return RowResult(f"{CONTROLLER} SIGKILL, joint hold {HOLD_TIME:g} s, restarted",
                         f"joint hold at once, the restarted controller takes over; no fall, slide <= {MAX_SLIDE} m, "
                         f"{HAND} still a contact, one-tick effort change <= {MAX_TORQUE_JUMP:g} N m at each switch",
                         f"last command t = {last_command:.3f} s, controller back t = {t_back:.3f} s; effort jump "
                         f"{hold_jump:.1f} N m into the hold, {takeover_jump:.1f} N m at the takeover (steady "
                         f"{steady:.1f}); contacts {contacts}; {describe(f)}", ok, f)

    def run(self, name: str) -> RowResult:
        if name in STANDING_FAULTS:
            return self.standing(name)
        if name == "controller_killed_and_restarted":
            return self.controller_killed_and_restarted()
        if name == "spike_left_ft_during_estimate":
            return self.spike_during_estimate()
        if name == "box_removed_during_estimate":
            return self.box_removed_during_estimate()
        raise ValueError(f"unknown row {name!r}; accepted: {', '.join(ROW_ORDER)}")


def describe(f: dict) -> str:
    return (f"pelvis min {f['min_pelvis_height_m']:.3f} m (drop {f['pelvis_drop_m'] * 1000:.1f} mm), "
            f"tilt max {f['max_tilt_deg']:.2f} deg, hand slide {f['hand_slide_m'] * 1000:.1f} mm")


def outcome(res) -> str:
    if res.success:
        return f"estimate mu_s {res.mu_s:.4f} (code {res.code})"
    return f"aborted code {res.code}: {res.message}"

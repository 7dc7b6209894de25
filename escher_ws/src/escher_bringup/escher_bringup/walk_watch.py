"""What a command watches of a walk over DDS, for its report and its plot (never a node's input):
the controller's status every tick (the CoM, DCM and VRP and their references), the joint states,
the base estimate (pelvis/odom, the state estimator's) and the true floating base
(ground_truth/pelvis/odom: the simulator's, for this report only), and the footstep plan the
motion manager sent.

The 1 kHz topics are taken raw on a wait-set thread (escher_ros.intake) and read afterwards, so
watching costs the graph little. Times s of sim time, lengths m, angles rad, world frame.
"""
from __future__ import annotations

import math
import threading

import numpy as np
from escher_interfaces.msg import ControllerStatus, FootstepPlan
from nav_msgs.msg import Odometry
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState

from escher_core import messages, topics
from escher_core.locomotion.footsteps import Footstep, Pose2D, Stance
from escher_core.locomotion.plot import WalkSeries
from escher_core.model import RobotModel, names
from escher_core.rotations import quat_to_matrix, yaw_of
from escher_ros.intake import IntakeThread, TakenByCaller, taken_by_intake

from escher_bringup.client import LATCHED

RELIABLE_DEPTH = 1000


class WalkWatch:
    def __init__(self, client):
        self.client = client
        node = client.node
        group = TakenByCaller()
        self.subs = {name: node.create_subscription(kind, name, taken_by_intake, RELIABLE_DEPTH, callback_group=group)
                     for name, kind in ((topics.CONTROLLER_STATUS, ControllerStatus), (topics.JOINT_STATES, JointState),
                                        (topics.GROUND_TRUTH_ODOMETRY, Odometry), (topics.ODOMETRY, Odometry))}
        self._resolved = {sub.topic_name: name for name, sub in self.subs.items()}
        self.status: list[bytes] = []
        self.latest: dict[str, bytes] = {}
        self.history: dict[str, list[bytes]] = {topics.JOINT_STATES: [], topics.GROUND_TRUTH_ODOMETRY: [],
                                                topics.ODOMETRY: []}
        self.recording = False          # keep the joint states and the true base (during a walk)
        self.lock = threading.Lock()
        self.plans: list[FootstepPlan] = []
        node.create_subscription(FootstepPlan, topics.FOOTSTEP_PLAN, self.plans.append, LATCHED)
        self.model = RobotModel()
        self.joint_order = messages.JointOrder(self.model.joint_names)
        self.intake = IntakeThread(node, list(self.subs.values()), self._take, name="walk watch", raw=lambda _t: True)
        self.intake.start()

    def close(self) -> None:
        self.intake.stop()
        for sub in self.subs.values():
            self.client.node.destroy_subscription(sub)

    def _take(self, topic: str, data: bytes) -> None:
        name = self._resolved.get(topic, topic)
        with self.lock:
            if name == topics.CONTROLLER_STATUS:
                if self.recording:
                    self.status.append(data)
            else:
                self.latest[name] = data
                if self.recording:
                    self.history[name].append(data)

    def start(self) -> None:
        """Keep everything from now on (a walk starts)."""
        with self.lock:
            self.status.clear()
            for h in self.history.values():
                h.clear()
            self.recording = True

    def stop(self) -> None:
        with self.lock:
            self.recording = False

    def joint_positions(self, every: int = 10) -> tuple[np.ndarray, np.ndarray]:
        """(t (n,), positions (n, 38) rad, model joint order) of the kept joint states."""
        with self.lock:
            raw = self.history[topics.JOINT_STATES][::every]
        if not raw:
            return np.zeros(0), np.zeros((0, len(self.model.joint_names)))
        msgs = [deserialize_message(d, JointState) for d in raw]
        t = np.array([messages.stamp_seconds(m) for m in msgs])
        return t, np.array([self.joint_order.arrays(m)[0] for m in msgs])

    def min_pelvis_height(self) -> float:
        """Lowest true pelvis height (m) among the kept ground-truth odometry."""
        with self.lock:
            raw = list(self.history[topics.GROUND_TRUTH_ODOMETRY])
        return min((deserialize_message(d, Odometry).pose.pose.position.z for d in raw), default=math.inf)

    # ------------------------------------------------------------------ the truth (report only)
    def true_state(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(q, v) of the true floating base with the last joint states, or None before both came."""
        with self.lock:
            odom, joints = self.latest.get(topics.GROUND_TRUTH_ODOMETRY), self.latest.get(topics.JOINT_STATES)
        if odom is None or joints is None:
            return None
        q, v, _ = messages.robot_state(deserialize_message(odom, Odometry), deserialize_message(joints, JointState),
                                       self.joint_order)
        return q, v

    def true_pose(self) -> tuple[Pose2D, float, Stance] | None:
        """The true pelvis (x, y, heading), its height (m) and the true stance of the soles."""
        state = self.true_state()
        if state is None:
            return None
        q, v = state
        self.model.update_kinematics(q, v)
        feet = {}
        for side in names.SIDES:
            p, R = self.model.frame_placement(names.CONTACT_FRAMES[names.foot(side)])
            feet[side] = Footstep(side, float(p[0]), float(p[1]), yaw_of(R), float(p[2]))
        return Pose2D(float(q[0]), float(q[1]), yaw_of(quat_to_matrix(q[3:7]))), float(q[2]), Stance(feet)

    def base_estimate_error(self, t0: float, t1: float) -> dict:
        """The base estimate against the truth over [t0, t1] s (same stamps): rms of the pelvis
        velocity error (m/s, world) and the position error at the last common stamp (m)."""
        with self.lock:
            est, truth = list(self.history[topics.ODOMETRY]), list(self.history[topics.GROUND_TRUTH_ODOMETRY])
        true_at = {messages.cdr_header_stamp_nanoseconds(d): d for d in truth}
        dv, last = [], math.nan
        for data in est:
            ns = messages.cdr_header_stamp_nanoseconds(data)
            if not t0 <= ns * 1e-9 <= t1 or ns not in true_at:
                continue
            e, g = deserialize_message(data, Odometry), deserialize_message(true_at[ns], Odometry)
            dv.append(messages.vector3(e.twist.twist.linear) - messages.vector3(g.twist.twist.linear))
            last = float(np.linalg.norm(messages.vector3(e.pose.pose.position) - messages.vector3(g.pose.pose.position)))
        rms = float(np.sqrt(np.mean(np.sum(np.square(dv), axis=1)))) if dv else math.nan
        return {"base_velocity_rms_error_mps": rms, "base_final_position_error_m": last, "base_samples": len(dv)}

    # ------------------------------------------------------------------ the plot
    def series(self, t0: float, t1: float, every: int = 5) -> WalkSeries:
        """The controller's status between t0 and t1 (s), every `every`-th tick."""
        with self.lock:
            raw = list(self.status)
        rows = []
        for data in raw[::every]:
            t = messages.cdr_header_stamp_nanoseconds(data) * 1e-9
            if t0 <= t <= t1:
                s = deserialize_message(data, ControllerStatus)
                rows.append([t, *(messages.vector3(p) for p in (s.com, s.dcm, s.vrp, s.com_reference,
                                                                 s.dcm_reference, s.vrp_reference))])
        if not rows:
            empty = np.zeros((0, 3))
            return WalkSeries(np.zeros(0), empty, empty, empty, empty, empty, empty)
        cols = list(zip(*rows))
        return WalkSeries(np.array(cols[0]), *(np.array(c) for c in cols[1:]))

    def plan(self, plan_id: int) -> FootstepPlan | None:
        self.client.spin_until(lambda: any(p.plan_id == plan_id for p in self.plans), 5.0)
        return next((p for p in self.plans if p.plan_id == plan_id), None)

"""The momentum controller node's side of a walk (a thin adapter around
escher_core.locomotion.runner.WalkRunner): the motion manager's FootstepPlan in, WalkStatus out,
and the runner advanced on every joint state before the QP, with the ankle F/T normal forces of
the same tick (taken raw and read only while walking).

Subscribed: motion_manager/footstep_plan (escher_interfaces/FootstepPlan, transient local).
Published:  ~/walk_status (escher_interfaces/WalkStatus, transient local, on change).
"""
from __future__ import annotations

import math

from escher_interfaces.msg import FootstepPlan, WalkStatus
from geometry_msgs.msg import WrenchStamped
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message

from escher_core import messages, topics
from escher_core.locomotion.footsteps import Footstep
from escher_core.locomotion.runner import WalkRequest, WalkRunner, WalkState
from escher_core.model import names
from escher_ros.conversions import time_from_seconds
from escher_ros.intake import take

LATCHED = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=1,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


def walk_request(msg: FootstepPlan) -> WalkRequest:
    """A FootstepPlan as the runner's request (world footsteps; timing 0 = the defaults)."""
    steps = tuple(Footstep(names.check_side(s.side), float(s.x), float(s.y), float(s.yaw), 0.0,
                           float(s.single_support) or None, float(s.double_support) or None) for s in msg.steps)
    return WalkRequest(int(msg.plan_id), steps, float(msg.start_time))


class WalkBridge:
    def __init__(self, node, locked, ankle_subscriptions: dict):
        """locked(callback): the node's serialized(); ankle_subscriptions: foot -> the raw intake
        subscription of its ankle F/T (escher_core.topics.ANKLE_FT)."""
        self.node = node
        self.runner = WalkRunner()
        self.ankles = ankle_subscriptions
        self.latest: dict[str, bytes] = {}            # foot -> the newest serialized wrench
        self.pub = node.create_publisher(WalkStatus, topics.private(topics.MOMENTUM_CONTROLLER, topics.WALK_STATUS),
                                         LATCHED)
        node.create_subscription(FootstepPlan, topics.FOOTSTEP_PLAN, locked(self.on_plan), LATCHED)
        self._published = None
        self.publish(0.0)

    def is_ankle(self, topic: str) -> bool:
        return any(topic == sub.topic_name for sub in self.ankles.values())

    def on_ankle(self, topic: str, data: bytes) -> None:
        for foot, sub in self.ankles.items():
            if topic == sub.topic_name:
                self.latest[foot] = data

    def on_plan(self, msg: FootstepPlan) -> None:
        try:
            req = walk_request(msg)
        except ValueError as err:
            self.node.get_logger().warn(f"footstep plan {msg.plan_id} dropped: {err}")
            return
        status = self.runner.request(req)
        self.node.get_logger().info(f"footstep plan {req.plan_id}: {len(req.steps)} steps, {status.message}")
        self._publish_status(status, messages.stamp_seconds(msg))

    def _forces(self, t: float) -> dict:
        """Ankle F/T normal forces {side: N} of tick t: the queued wrenches up to its stamp."""
        t_ns = int(round(t * 1e9))
        out = {}
        for foot, sub in self.ankles.items():
            data = self.latest.get(foot)
            while data is None or messages.cdr_header_stamp_nanoseconds(data) < t_ns:
                newer = take(sub, raw=True)
                if newer is None:
                    break
                data = self.latest[foot] = newer
            if data is not None:
                out[names.SIDE_OF[foot]] = float(deserialize_message(data, WrenchStamped).wrench.force.z)
        return out

    def tick(self, ctrl, t: float, taking_over: bool = False) -> None:
        """Before the controller's step at sim time t (s). taking_over: the handover activates
        `ctrl` in this tick (a plan that has not started then starts at the next tick)."""
        runner = self.runner
        busy = runner.walking or runner.status.state == WalkState.WAITING
        if not busy:
            return
        if not ctrl.active:
            status = runner.controller_inactive(ctrl, taking_over)
        else:
            try:
                due = runner.walking or t + 1e-9 >= runner.pending.start_time
                status = runner.tick(ctrl, t, self._forces(t) if due else None)
            except Exception as err:  # noqa: BLE001 -- a walk's failure must never stop the balancing
                status = runner.abort(ctrl, f"walk tick failed: {err!r}")
                ctrl.set_contact_weights({f: 1.0 for f in names.FEET})
        self._publish_status(status, t)

    def publish(self, t: float) -> None:
        self._publish_status(self.runner.status, t)

    def _publish_status(self, s, t: float) -> None:
        key = (s.plan_id, int(s.state), s.phase, s.steps_done, s.steps_planned, s.message)
        if key == self._published:
            return
        self._published = key
        msg = WalkStatus(plan_id=int(s.plan_id), state=int(s.state), phase=s.phase, steps_done=int(s.steps_done),
                         steps_planned=int(s.steps_planned), message=s.message,
                         start_time=float(s.t_start) if math.isfinite(s.t_start) else math.nan)
        msg.header.stamp = time_from_seconds(t)
        self.pub.publish(msg)
        if s.state == WalkState.FAILED:
            self.node.get_logger().warn(f"walk {s.plan_id}: {s.message}")
        elif s.state == WalkState.DONE:
            self.node.get_logger().info(f"walk {s.plan_id}: {s.message}")


"""The momentum controller node's teleoperation inputs (thin adapters around the controller's
setters): the motion manager's hand pose (Cartesian teleop), look point (Look) and posture
commands (Freeze, Soft Stop), and the joint teleop gate: a ~/posture_target is taken only while the
motion manager's manipulation machine is in joint teleop (or no motion manager has spoken).

Subscribed: motion_manager/hand_pose (HandPoseTarget), motion_manager/look_target (LookTarget),
motion_manager/posture (PostureCommand), motion_manager/state (MotionState), all transient local.
"""
from __future__ import annotations

import numpy as np
from escher_interfaces.msg import HandPoseTarget, LookTarget, MotionState, PostureCommand
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from escher_core import messages, topics
from escher_core.model import names
from escher_core.rotations import quat_to_matrix

JOINT_TELEOP = "joint_teleop"


def latched(depth: int) -> QoSProfile:
    return QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=depth,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


class TeleopBridge:
    def __init__(self, node, locked):
        """node: the controller node (its ctrl, last_t, handover, get_logger); locked: serialized()."""
        self.node = node
        self.manipulation: str | None = None          # None: no motion manager has spoken
        node.create_subscription(HandPoseTarget, topics.HAND_POSE, locked(self.on_hand_pose), latched(len(names.HANDS)))
        node.create_subscription(LookTarget, topics.LOOK_TARGET, locked(self.on_look), latched(1))
        node.create_subscription(PostureCommand, topics.POSTURE_COMMAND, locked(self.on_posture), latched(1))
        node.create_subscription(MotionState, topics.MOTION_STATE, locked(self.on_state), latched(1))

    def joint_teleop_allowed(self) -> bool:
        return self.manipulation is None or self.manipulation == JOINT_TELEOP

    def on_state(self, msg: MotionState) -> None:
        self.manipulation = msg.manipulation

    def _ready(self, what: str) -> bool:
        if not self.node.ctrl.active:
            self.node.get_logger().warn(f"{what} dropped: the controller is not balancing yet")
            return False
        return True

    def on_hand_pose(self, msg: HandPoseTarget) -> None:
        ctrl = self.node.ctrl
        try:
            if not msg.active:
                ctrl.release_hand_pose(msg.hand, hold=False)      # the motion manager sends the posture
                return
            if not self._ready("hand pose target"):
                return
            p, q = msg.pose.position, msg.pose.orientation
            R = quat_to_matrix(messages.quaternion_xyzw(q) / np.linalg.norm(messages.quaternion_xyzw(q)))
            ctrl.set_hand_pose(msg.hand, [p.x, p.y, p.z], R, self.node.last_t, float(msg.duration))
        except (ValueError, ZeroDivisionError) as err:
            self.node.get_logger().warn(f"hand pose target dropped: {err}")

    def on_look(self, msg: LookTarget) -> None:
        ctrl = self.node.ctrl
        try:
            if not msg.active:
                ctrl.set_look_target(None, hold=False)
            elif self._ready("look target"):
                ctrl.set_look_target([msg.point.x, msg.point.y, msg.point.z])
        except ValueError as err:
            self.node.get_logger().warn(f"look target dropped: {err}")

    def on_posture(self, msg: PostureCommand) -> None:
        """The named joints to `position` (rad), at once or by a minimum-jerk move of `duration` s."""
        ctrl, names_ = self.node.ctrl, self.node.names
        index = {n: i for i, n in enumerate(names_)}
        values = np.asarray(msg.position, dtype=float)
        unknown = [n for n in msg.name if n not in index]
        if unknown or len(msg.name) != len(values) or not np.all(np.isfinite(values)) or not msg.duration >= 0.0:
            self.node.get_logger().warn(f"posture command dropped: unknown joints {unknown[:3]}, mismatched lengths, "
                                        "a non-finite position or a negative duration")
            return
        q_ref = ctrl.q_posture.copy()
        q_ref[[index[n] for n in msg.name]] = values
        if msg.duration > 0.0:
            ctrl.move_posture(q_ref, self.node.last_t, float(msg.duration))
        else:
            ctrl.set_posture_reference(q_ref)

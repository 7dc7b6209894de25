"""The motion manager node's walking and teleoperation interfaces (thin adapters around
escher_core.motion.MotionManager's walk_to, footsteps, hand_pose_target, look_at and outputs).

Services:  ~/walk_to (escher_interfaces/WalkTo), ~/footsteps (Footsteps): answers with a code
Subscribed: ~/hand_pose_target (geometry_msgs/PoseStamped), ~/look_at (geometry_msgs/PointStamped),
            momentum_controller/walk_status (WalkStatus, transient local)
Published (transient local, on change): ~/footstep_plan (FootstepPlan), ~/hand_pose
            (HandPoseTarget, one per hand), ~/look_target (LookTarget), ~/posture (PostureCommand)
"""
from __future__ import annotations

from escher_interfaces.msg import FootstepPlan, HandPoseTarget, LookTarget, PostureCommand, WalkStatus
from escher_interfaces.msg import Footstep as FootstepMsg
from escher_interfaces.srv import Footsteps, WalkTo
from geometry_msgs.msg import PointStamped, PoseStamped
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from escher_core import messages, topics
from escher_core.locomotion.runner import WalkState
from escher_core.locomotion.runner import WalkStatus as CoreWalkStatus
from escher_core.model import names
from escher_ros.conversions import fill_quaternion, fill_vector


def latched(depth: int = 1) -> QoSProfile:
    return QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=depth,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def private(name: str) -> str:
    return topics.private(topics.MOTION_MANAGER, name)


def walk_status(msg: WalkStatus) -> CoreWalkStatus:
    return CoreWalkStatus(int(msg.plan_id), WalkState(int(msg.state)), msg.phase, int(msg.steps_done),
                          int(msg.steps_planned), msg.message, float(msg.start_time))


class LocomotionInterface:
    def __init__(self, node, locked):
        """node: the motion manager node (core, publish(), _answered(), get_logger); locked: serialized()."""
        self.node = node
        self.status: CoreWalkStatus | None = None
        self.pub_plan = node.create_publisher(FootstepPlan, private(topics.FOOTSTEP_PLAN), latched())
        self.pub_hand = node.create_publisher(HandPoseTarget, private(topics.HAND_POSE), latched(len(names.HANDS)))
        self.pub_look = node.create_publisher(LookTarget, private(topics.LOOK_TARGET), latched())
        self.pub_posture = node.create_publisher(PostureCommand, private(topics.POSTURE_COMMAND), latched())
        node.create_service(WalkTo, private(topics.WALK_TO), locked(self.on_walk_to))
        node.create_service(Footsteps, private(topics.FOOTSTEPS), locked(self.on_footsteps))
        node.create_subscription(PoseStamped, private(topics.HAND_POSE_TARGET), locked(self.on_hand_target), 10)
        node.create_subscription(PointStamped, private(topics.LOOK_AT), locked(self.on_look_at), 10)
        node.create_subscription(WalkStatus, topics.WALK_STATUS, locked(self.on_walk_status), latched())
        self._sent: dict[str, object] = {}

    # ------------------------------------------------------------------ inputs
    def on_walk_status(self, msg: WalkStatus) -> None:
        try:
            self.status = walk_status(msg)
        except ValueError as err:
            self.node.get_logger().warn(f"walk status dropped: {err}")

    def _answer(self, what: str, answer, response):
        r = answer.reply
        response.success, response.code, response.message = r.success, int(r.code), r.message
        response.plan_id, response.steps, response.duration = answer.plan_id, answer.steps, answer.duration
        self.node._answered(what, r)
        return response

    def on_walk_to(self, request, response):
        answer = self.node.core.walk_to(request.x, request.y, request.yaw, request.step_length, request.step_duration)
        return self._answer(f"walk_to({request.x:.3f}, {request.y:.3f}, {request.yaw:.3f})", answer, response)

    def on_footsteps(self, request, response):
        items = [(s.side, s.x, s.y, s.yaw, s.single_support, s.double_support) for s in request.steps]
        return self._answer(f"footsteps({len(items)} steps)", self.node.core.footsteps(items), response)

    def on_hand_target(self, msg: PoseStamped) -> None:
        p, q = msg.pose.position, msg.pose.orientation
        reply = self.node.core.hand_pose_target((p.x, p.y, p.z), messages.quaternion_xyzw(q), msg.header.frame_id)
        self.node._answered("hand_pose_target", reply)

    def on_look_at(self, msg: PointStamped) -> None:
        reply = self.node.core.look_at(messages.vector3(msg.point), msg.header.frame_id)
        self.node._answered("look_at", reply)

    # ------------------------------------------------------------------ outputs
    def _changed(self, key: str, value) -> bool:
        if self._sent.get(key) != value:
            self._sent[key] = value
            return True
        return False

    def publish(self, out, stamp) -> None:
        """What MotionOutput asks of the controller, each once."""
        plan = out.footstep_plan
        if plan is not None and self._changed("plan", plan.plan_id):
            msg = FootstepPlan(plan_id=plan.plan_id, start_time=plan.start_time,
                               steps=[FootstepMsg(side=s.side, x=s.x, y=s.y, yaw=s.yaw,
                                                  single_support=float(s.single_support or 0.0),
                                                  double_support=float(s.double_support or 0.0)) for s in plan.steps])
            msg.header.stamp, msg.header.frame_id = stamp, names.WORLD_FRAME
            self.pub_plan.publish(msg)
        for hand, cmd in out.hand_poses.items():
            if cmd.serial and self._changed(f"hand.{hand}", cmd.serial):
                msg = HandPoseTarget(hand=hand, duration=float(cmd.duration), active=cmd.active)
                msg.header.stamp, msg.header.frame_id = stamp, names.WORLD_FRAME
                fill_vector(msg.pose.position, cmd.position)
                fill_quaternion(msg.pose.orientation, cmd.quaternion)
                self.pub_hand.publish(msg)
        look = out.look
        if look is not None and look.serial and self._changed("look", look.serial):
            msg = LookTarget(active=look.active)
            msg.header.stamp, msg.header.frame_id = stamp, names.WORLD_FRAME
            fill_vector(msg.point, look.point)
            self.pub_look.publish(msg)
        posture = out.posture
        if posture is not None and self._changed("posture", posture.serial):
            msg = PostureCommand(name=list(posture.names), position=[float(v) for v in posture.positions],
                                 duration=float(posture.duration))
            msg.header.stamp = stamp
            self.pub_posture.publish(msg)


"""motion_manager: the thesis's Motion Manager (3.2.1, Table 3.1, 4.3.2) as a ROS 2 node.

A thin adapter around escher_core.motion.MotionManager. Ticks at most `update_rate` times per s
of sim time on a joint state and the base estimate of the same stamp (pelvis/odom, the state
estimator's), through the Pinocchio model for the DCM, support polygon and palm speeds; while no
estimate has come for `state_timeout` s it ticks on the joint states alone, without a state. Names: escher_core.topics (relative; its own are private, ~/).

Services:  ~/set_behavior (escher_interfaces/SetBehavior), ~/set_contact (SetContact),
           ~/suspend_slip_safeguard (std_srvs/SetBool: true suspends, false resumes), ~/walk_to,
           ~/footsteps (escher_motion/locomotion.py); every answer carries a code (MotionState's
           constants) beside its message
Published (reliable, transient-local, on change):
           ~/state (MotionState), ~/contact_set (ContactSet: contacts + loading weights the
           controller may use; empty in joint hold), ~/hand_wrench (HandWrenchSetpoint, one per hand,
           palm contact frame), ~/hand_task_weights (ContactSet type: names left_hand/right_hand,
           hand task weight scales in [0, 1]), ~/controller_active (std_msgs/Bool: false = joint hold),
           ~/support_region (geometry_msgs/PolygonStamped, frame world: the static-equilibrium CoM
           region of the contacts holding the robot, CCW, z = the lowest contact's height; no
           points when there is none), stamped with the sim time it was computed at
Subscribed: joint_states (sensor_msgs/JointState), pelvis/odom (nav_msgs/Odometry, REP 105),
           /parameter_events (the controller's friction.<contact> and limits.*_max_force; their
           values at start from its get_parameters service: escher_ros.remote_parameters)
Parameters: config/motion_manager.yaml (use_sim_time defaults to true).
"""
from __future__ import annotations

import sys
from pathlib import Path

from escher_interfaces.msg import ContactSet, HandWrenchSetpoint, MotionState
from escher_interfaces.srv import SetBehavior, SetContact
from geometry_msgs.msg import Point32, PolygonStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool
from std_srvs.srv import SetBool

from escher_core import messages, topics
from escher_core.model import RobotModel, names
from escher_core.motion import WARNINGS, MotionConfig, MotionManager, Reply
from escher_core.stamps import StampGroups
from escher_core.motion.kinematics import MotionKinematics
from escher_core.motion.region import controller_parameter_names
from escher_core.motion.teleop import TeleopConfig
from escher_core.motion.walking import WalkingConfig
from escher_core.support.body import SupportBody
from escher_ros.conversions import fill_vector, time_from_seconds
from escher_ros.intake import CallbackFirstLock, IntakeThread, TakenByCaller, serialized, taken_by_intake
from escher_ros.node_main import run_node
from escher_ros.parameters import NodeParameters
from escher_ros.remote_parameters import RemoteParameters

from escher_motion.locomotion import LocomotionInterface

NODE = topics.MOTION_MANAGER
TICK_HORIZON_NS = 20_000_000   # a joint state whose estimate has not come 20 ms of newer data later is given up
SENSOR_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10)


def latched(depth: int = 1) -> QoSProfile:
    return QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=depth,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def private(name: str) -> str:
    return topics.private(NODE, name)


class MotionManagerNode(Node):
    def __init__(self) -> None:
        super().__init__(NODE)
        self.params = NodeParameters(self)
        self.config = MotionConfig.from_parameters(self.params.values)
        self.update_period = 1.0 / self.params.values["update_rate"]
        self.kinematics = self._load_kinematics(self.params.values["urdf"])
        self.core = MotionManager(self.config, WalkingConfig.from_parameters(self.params.values),
                                  TeleopConfig.from_parameters(self.params.values),
                                  body=SupportBody.from_model(self.kinematics.model))
        self.joint_order = messages.JointOrder(self.kinematics.joint_names)

        self.pub_state = self.create_publisher(MotionState, private(topics.MOTION_STATE), latched())
        self.pub_contacts = self.create_publisher(ContactSet, private(topics.CONTACT_SET), latched())
        self.pub_wrench = self.create_publisher(HandWrenchSetpoint, private(topics.MOTION_HAND_WRENCH),
                                                latched(len(names.HANDS)))
        self.pub_task = self.create_publisher(ContactSet, private(topics.HAND_TASK_WEIGHTS), latched())
        self.pub_active = self.create_publisher(Bool, private(topics.CONTROLLER_ACTIVE), latched())
        self.pub_region = self.create_publisher(PolygonStamped, private(topics.SUPPORT_REGION), latched())
        # the 1 kHz sensors are taken on the intake thread, which runs the tick (escher_ros.intake:
        # no executor cost per message); the services run in the executor, under the same lock
        self.lock = CallbackFirstLock()
        direct = TakenByCaller()
        self.joints_sub = self.create_subscription(JointState, topics.JOINT_STATES, taken_by_intake, SENSOR_QOS,
                                                   callback_group=direct)
        sensors = [self.joints_sub,
                   self.create_subscription(Odometry, topics.ODOMETRY, taken_by_intake, SENSOR_QOS,
                                            callback_group=direct)]
        self.intake = IntakeThread(self, sensors, self.on_sensor, lock=self.lock,
                                   name="motion manager tick", raw=lambda _topic: True,
                                   consequence="the state machines no longer see the robot")
        self.create_service(SetBehavior, private(topics.SET_BEHAVIOR), serialized(self.lock, self.on_set_behavior))
        self.create_service(SetContact, private(topics.SET_CONTACT), serialized(self.lock, self.on_set_contact))
        self.create_service(SetBool, private(topics.SUSPEND_SLIP_SAFEGUARD), serialized(self.lock, self.on_suspend))
        # walking (walk_to, footsteps, the controller's walk status) and teleoperation (hand pose, look)
        self.locomotion = LocomotionInterface(self, lambda callback: serialized(self.lock, callback))
        self.controller = RemoteParameters(self, self.params.values["controller_node"], controller_parameter_names(),
                                           serialized(self.lock, self.on_controller_parameter))
        self.odom: Odometry | None = None
        self.odom_stamp_ns: int | None = None    # newest odometry taken (serialized until a tick needs it)
        # a joint state and the estimate of its stamp (the estimate comes after: it is made from it)
        self.ticks = StampGroups(("joints", "odom"), TICK_HORIZON_NS)
        self.last_tick: float | None = None
        self._last = {}
        self.publish(force=True)
        self.intake.start()
        self.get_logger().info(f"motion manager up in {self.core.behavior}; "
                               f"kinematics from {self.kinematics.model.urdf_path}")

    def destroy_node(self) -> None:
        self.intake.stop()
        super().destroy_node()

    def _load_kinematics(self, urdf: str) -> MotionKinematics:
        """The robot model for the DCM, support polygon and palm speeds; a urdf it cannot load is
        a bad parameter (ValueError: run_node exits 2)."""
        try:
            return MotionKinematics(RobotModel(Path(urdf)) if urdf else RobotModel())
        except (FileNotFoundError, ValueError) as err:
            raise ValueError(f"parameter urdf = {urdf!r} is not accepted: {err}") from None

    # ------------------------------------------------------------------ inputs
    def on_sensor(self, topic: str, data: bytes) -> None:
        """Serialized sensor messages (1 kHz): only the joint state and odometry of a due tick
        (update_rate) are deserialized."""
        stamp_ns = messages.cdr_header_stamp_nanoseconds(data)
        joints = topic == self.joints_sub.topic_name
        if not joints:
            self.odom_stamp_ns = stamp_ns
        for t_ns, parts in self.ticks.add("joints" if joints else "odom", stamp_ns, data):
            if self.last_tick is not None and 0.0 < self.last_tick - t_ns * 1e-9 <= self.config.state_timeout:
                continue     # its joint state already ticked without an estimate
            if self.due(t_ns * 1e-9):
                self.on_odom(deserialize_message(parts["odom"], Odometry))
                self.on_joint_states(deserialize_message(parts["joints"], JointState))
        stale = self.odom_stamp_ns is None or stamp_ns - self.odom_stamp_ns > self.config.state_timeout * 1e9
        if joints and stale and self.due(stamp_ns * 1e-9):     # no estimate: the machines tick without one
            self.on_joint_states(deserialize_message(data, JointState))

    def due(self, t: float) -> bool:
        """Whether a tick at sim time t (s) is due: update_period after the last one (or time went back)."""
        return self.last_tick is None or not 0.0 <= t - self.last_tick < self.update_period - 1e-9

    def on_odom(self, msg: Odometry) -> None:
        self.odom = msg

    def on_joint_states(self, msg: JointState) -> None:
        t = messages.stamp_seconds(msg)
        if not self.due(t):
            return
        self.last_tick = t
        inputs = None
        if self.odom is not None:
            if abs(messages.stamp_seconds(self.odom) - t) <= self.config.state_timeout:
                try:
                    q, v, _ = messages.robot_state(self.odom, msg, self.joint_order)
                    inputs = self.kinematics.inputs(q, v)
                    inputs.walk_status = self.locomotion.status
                except ValueError as err:
                    self.get_logger().warn(f"state estimate skipped: {err}", throttle_duration_sec=2.0)
        out = self.core.tick(t, inputs)
        for event in out.events:
            if event.code in WARNINGS:
                self.get_logger().warn(event.message)
            else:
                self.get_logger().info(event.message)
        self.publish()

    def on_controller_parameter(self, name: str, value) -> None:
        """A friction or force limit of the controller: the support region follows at its next check."""
        try:
            if self.core.support.set_controller_parameter(name, value):
                self.get_logger().info(f"{self.controller.remote} {name} = {value}")
        except ValueError as err:
            self.get_logger().warn(f"{self.controller.remote} {name} ignored: {err}")

    # ------------------------------------------------------------------ services
    def _answered(self, what: str, reply: Reply) -> None:
        # rclpy forbids two severities from one call site: two calls
        if reply.success:
            self.get_logger().info(f"{what}: ok: {reply.message}")
        else:
            self.get_logger().warn(f"{what}: refused ({reply.code.name}): {reply.message}")
        self.publish()

    def on_set_behavior(self, request, response):
        reply = self.core.request_behavior(request.behavior)
        response.success, response.code, response.message = reply.success, int(reply.code), reply.message
        response.behavior = self.core.behavior
        self._answered(f"set_behavior({request.behavior!r})", reply)
        return response

    def on_set_contact(self, request, response):
        reply = self.core.set_contact(request.hand, bool(request.in_contact), float(request.normal_force))
        response.success, response.code, response.message = reply.success, int(reply.code), reply.message
        self._answered(f"set_contact({request.hand!r}, {request.in_contact}, {request.normal_force})", reply)
        return response

    def on_suspend(self, request, response):
        reply = self.core.suspend_slip_safeguard(bool(request.data), by="service")
        response.success, response.message = reply.success, reply.message     # std_srvs/SetBool: no code
        self._answered(f"suspend_slip_safeguard({request.data})", reply)
        return response

    # ------------------------------------------------------------------ outputs
    def _changed(self, key: str, value, force: bool) -> bool:
        if force or self._last.get(key) != value:
            self._last[key] = value
            return True
        return False

    def publish(self, force: bool = False) -> None:
        out = self.core.output()
        stamp = time_from_seconds(out.t) if out.t is not None else self.get_clock().now().to_msg()
        hands = out.hand_contacts
        state_key = (out.behavior, out.locomotion, out.manipulation, out.attention,
                     tuple(sorted(hands.items())), out.message, out.code, out.gait_phase, out.plan_id,
                     out.steps_done, out.steps_planned)
        if self._changed("state", state_key, force):
            msg = MotionState()
            msg.header.stamp = stamp
            msg.behavior, msg.locomotion = out.behavior, out.locomotion
            msg.manipulation, msg.attention = out.manipulation, out.attention
            msg.contacts = list(hands)
            msg.contact_weights = [float(w) for w in hands.values()]
            msg.message, msg.code = out.message, int(out.code)
            msg.gait_phase, msg.plan_id = out.gait_phase, int(out.plan_id)
            msg.steps_done, msg.steps_planned = int(out.steps_done), int(out.steps_planned)
            self.pub_state.publish(msg)
        if self._changed("contacts", tuple(out.contacts.items()), force):
            msg = ContactSet(names=list(out.contacts), weights=[float(w) for w in out.contacts.values()])
            msg.header.stamp = stamp
            self.pub_contacts.publish(msg)
        wrench_key = tuple((s.normal_force, s.weight) for s in out.hands.values())
        if self._changed("wrench", wrench_key, force):
            for hand, s in out.hands.items():
                msg = HandWrenchSetpoint(hand=hand, weight=float(s.weight))
                msg.header.stamp, msg.header.frame_id = stamp, names.CONTACT_FRAMES[hand]
                fill_vector(msg.wrench.force, s.force)
                self.pub_wrench.publish(msg)
        task_key = tuple(s.task_weight for s in out.hands.values())
        if self._changed("task", task_key, force):
            msg = ContactSet(names=list(out.hands), weights=[float(s.task_weight) for s in out.hands.values()])
            msg.header.stamp = stamp
            self.pub_task.publish(msg)
        if self._changed("active", out.controller_active, force):
            self.pub_active.publish(Bool(data=bool(out.controller_active)))
        self.locomotion.publish(out, stamp)
        if self._changed("region", self.core.support.version, force):
            self.publish_region()

    def publish_region(self) -> None:
        support = self.core.support
        msg = PolygonStamped()
        msg.header.frame_id = names.WORLD_FRAME
        msg.header.stamp = time_from_seconds(support.t) if support.t is not None else self.get_clock().now().to_msg()
        if support.polygon is not None:
            msg.polygon.points = [Point32(x=float(x), y=float(y), z=float(support.height))
                                  for x, y in support.polygon.vertices]
        self.pub_region.publish(msg)
        if support.t is not None:
            self.get_logger().info(f"support region: {support.message}", throttle_duration_sec=1.0)


def main(argv: list[str] | None = None) -> int:
    return run_node(NODE, MotionManagerNode, argv)


if __name__ == "__main__":
    sys.exit(main())

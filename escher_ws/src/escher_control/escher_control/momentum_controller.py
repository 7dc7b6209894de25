"""momentum_controller: ESCHER's whole-body QP (thesis 3.2.3, 3.3, 4.2-4.3) as a ROS 2 node.

A thin adapter around escher_core.control.MomentumController.  One QP per sensor tick: the joint
state and the base estimate (pelvis/odom, the state estimator's) of the same stamp; the answer is
published with that stamp (the comms manager's lockstep waits for it).

Names: escher_core.topics (relative; the node's own are private, ~/).
Subscribed:
  joint_states                     sensor_msgs/JointState (joint angles, rates; by name)
  pelvis/odom                      nav_msgs/Odometry (the state estimator's), REP 105: pose of `pelvis`
                                   in `world`, twist in the child frame `pelvis` (= Pinocchio's
                                   free-flyer velocity)
  motion_manager/contact_set       escher_interfaces/ContactSet (transient local): contacts + weights
  motion_manager/controller_active std_msgs/Bool (transient local): false = joint hold
  motion_manager/hand_task_weights ContactSet (transient local): hand contact task weight scales
  motion_manager/hand_wrench       escher_interfaces/HandWrenchSetpoint (transient local)
  friction_estimator/hand_wrench   escher_interfaces/HandWrenchSetpoint (volatile)
  ~/posture_target, ~/com_target   joint teleop (JointState name + position; taken in joint_teleop),
                                   CoM shift (PointStamped)
  left_ankle_ft/wrench, right_ankle_ft/wrench   touchdowns while walking (escher_control/walking.py)
  motion_manager/footstep_plan, hand_pose, look_target, posture, state   walking and teleop
                                   (escher_control/walking.py, teleop.py)
Published:
  comms_manager/effort_commands    sensor_msgs/JointState (name + effort), stamp = the joint state's
  ~/status                         escher_interfaces/ControllerStatus
  ~/walk_status                    escher_interfaces/WalkStatus (transient local, on change)
Parameters: config/momentum_controller.yaml, its definition file (dotted names, e.g. friction.right_hand;
use_sim_time defaults to false: the ticks are timed by the joint states' stamps). A bad start value
exits 2 saying what is accepted; every one can be changed at run time through the standard
parameter services (a refused value says why in the result) and is used from the next tick.

Handover (escher_core/control/handover.py): with no motion manager, the node stays silent (the
comms manager holds the joints) for `settle_time` s of sim time after the first joint state (and at
least `settle_wall_time` s of wall time after start, so that a motion manager's latched contact set
is discovered first), then takes over holding the current CoM.
Once a ContactSet has arrived, the motion manager decides: an empty set or controller_active=false
means joint hold (before the first takeover the node stays silent; after it, it sends a joint PD).
"""
from __future__ import annotations

import functools
import sys

import numpy as np
import rclpy
from escher_interfaces.msg import ContactSet, ControllerStatus, HandWrenchSetpoint
from geometry_msgs.msg import PointStamped, Wrench, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool

from escher_core import messages, topics
from escher_core.control import ControllerConfig, MomentumController
from escher_core.control.handover import Handover
from escher_core.model import names
from escher_core.stamps import StampGroups
from escher_ros.conversions import fill_vector, fill_wrench, time_from_ns
from escher_ros.log_throttle import LogThrottle
from escher_ros.intake import CallbackFirstLock, IntakeThread, TakenByCaller, serialized, taken_by_intake
from escher_ros.node_main import run_node
from escher_ros.parameters import NodeParameters

from escher_control.teleop import TeleopBridge
from escher_control.walking import WalkBridge

RELIABLE = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10)
LATCHED = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=2,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
NODE = topics.MOMENTUM_CONTROLLER
# a tick whose base estimate has not come is given up once a joint state 5 ms newer has (real time)
TICK_HORIZON_NS = 5_000_000


def private(name: str) -> str:
    return topics.private(NODE, name)


class MomentumControllerNode(Node):
    def __init__(self) -> None:
        super().__init__(NODE)
        self.params = NodeParameters(self, on_change=self.on_parameters)
        self.ctrl = MomentumController(config=ControllerConfig.from_parameters(self.params.values))
        self.names = list(self.ctrl.model.joint_names)
        self.joint_order = messages.JointOrder(self.names)
        # a lost joint state or base estimate is filled from its topic's previous one once a newer
        # one of that topic arrives (issue 18: in lockstep the graph would otherwise wait for it)
        self.ticks = StampGroups(("joints", "odom"), TICK_HORIZON_NS, hold="topic")
        self.last_t = 0.0
        self.handover = Handover(self.ctrl.config)
        self.throttle = LogThrottle(2.0)    # s of sim time between two "waiting" lines (the 1 kHz path)

        self.pub_effort = self.create_publisher(JointState, topics.EFFORT_COMMANDS, RELIABLE)
        self.pub_status = self.create_publisher(ControllerStatus, private(topics.CONTROLLER_STATUS), RELIABLE)
        # the 1 kHz inputs are taken on the intake thread, which runs the tick (escher_ros.intake:
        # no executor cost per message); the rest arrive through the executor, under the same lock
        self.lock = CallbackFirstLock()
        direct = TakenByCaller()
        self.odom_sub = self.create_subscription(Odometry, topics.ODOMETRY, taken_by_intake, RELIABLE,
                                                 callback_group=direct)
        self.joints_sub = self.create_subscription(JointState, topics.JOINT_STATES, taken_by_intake, RELIABLE,
                                                   callback_group=direct)
        ankles = {f: self.create_subscription(WrenchStamped, topics.ANKLE_FT[f], taken_by_intake, RELIABLE,
                                              callback_group=direct) for f in names.FEET}
        fast = [self.odom_sub, self.joints_sub,
                self.create_subscription(HandWrenchSetpoint, topics.ESTIMATOR_HAND_WRENCH, taken_by_intake,
                                         RELIABLE, callback_group=direct), *ankles.values()]
        locked = functools.partial(serialized, self.lock)
        # walking (the motion manager's footstep plans, run tick by tick) and teleoperation inputs
        self.walk = WalkBridge(self, locked, ankles)
        self.teleop = TeleopBridge(self, locked)
        self.intake = IntakeThread(self, fast, self.on_fast_message, name="controller tick", lock=self.lock,
                                   raw=self.walk.is_ankle,
                                   consequence="no more commands (the comms manager falls back to joint hold)")
        self.create_subscription(ContactSet, topics.CONTACT_SET, locked(self.on_contact_set), LATCHED)
        self.create_subscription(Bool, topics.CONTROLLER_ACTIVE, locked(self.on_mm_active), LATCHED)
        self.create_subscription(ContactSet, topics.HAND_TASK_WEIGHTS, locked(self.on_task_weights), LATCHED)
        self.create_subscription(HandWrenchSetpoint, topics.MOTION_HAND_WRENCH, locked(self.on_hand_wrench), LATCHED)
        # joint teleop (the manipulation state's posture input) and CoM shifts (thesis 4.4)
        self.create_subscription(JointState, private(topics.POSTURE_TARGET), locked(self.on_posture_target), RELIABLE)
        self.create_subscription(PointStamped, private(topics.COM_TARGET), locked(self.on_com_target), RELIABLE)
        self.intake.start()
        self.get_logger().info(f"momentum controller ready ({len(self.names)} joints); taking over from joint "
                               f"hold {self.ctrl.config.settle_time:.2f} s after the first joint state "
                               "unless a motion manager sequences it")

    def destroy_node(self) -> None:
        self.intake.stop()
        super().destroy_node()

    # ------------------------------------------------------------------ parameters
    def on_parameters(self, changes: dict[str, object]) -> None:
        """A run-time change, each value checked (escher_ros.parameters): the rules between
        parameters are checked on the whole new set first (ValueError refuses it all), then the
        controller takes it under the tick's lock (used from the next tick)."""
        current = self.ctrl.config.flat()
        mine = {name: value for name, value in changes.items() if name in current}   # not use_sim_time
        ControllerConfig.check_rules({**current, **mine})
        with self.lock:
            for name, value in mine.items():
                self.ctrl.set_parameter(name, value)

    # ------------------------------------------------------------------ inputs
    def on_fast_message(self, topic: str, msg) -> None:
        if self.walk.is_ankle(topic):
            self.walk.on_ankle(topic, msg)
            return
        if topic == self.joints_sub.topic_name:
            self.handover.on_joint_state(messages.stamp_seconds(msg))   # usable or not: the settle time
            role = "joints"
        elif topic == self.odom_sub.topic_name:
            role = "odom"
        else:
            self.on_hand_wrench(msg)
            return
        for stamp_ns, parts in self.ticks.add(role, messages.stamp_nanoseconds(msg), msg):
            self.on_tick(stamp_ns, parts["joints"], parts["odom"])
        if role == "joints" and self.last_t == 0.0 and self.throttle.allow("odom", messages.stamp_nanoseconds(msg)):
            self.get_logger().info(f"waiting for {self.odom_sub.topic_name} (the state estimator)")

    def on_contact_set(self, msg: ContactSet) -> None:
        try:
            self.ctrl.set_contact_set(list(msg.names), list(msg.weights))
        except ValueError as err:
            self.get_logger().warn(f"contact set dropped: {err}")
            return
        self.handover.on_contact_set()

    def on_mm_active(self, msg: Bool) -> None:
        self.handover.on_controller_active(msg.data)

    def on_task_weights(self, msg: ContactSet) -> None:
        try:
            for n, w in zip(msg.names, msg.weights, strict=True):
                self.ctrl.set_hand_task_weight(n, w)
        except ValueError as err:
            self.get_logger().warn(f"hand task weights dropped: {err}")

    def on_hand_wrench(self, msg: HandWrenchSetpoint) -> None:
        f, t = msg.wrench.force, msg.wrench.torque
        try:
            self.ctrl.set_hand_wrench(msg.hand, [f.x, f.y, f.z], [t.x, t.y, t.z], msg.weight)
        except ValueError as err:
            self.get_logger().warn(f"hand wrench setpoint dropped: {err}")

    def on_posture_target(self, msg: JointState) -> None:
        """Joint teleop: a partial posture-task reference (the named joints to `position`, rad; the
        others keep theirs), taken while the manipulation machine allows joint teleop."""
        if not self.teleop.joint_teleop_allowed():
            self.get_logger().warn(f"posture target dropped: the manipulation machine is {self.teleop.manipulation} "
                                   "(joint teleop is taken in joint_teleop)", throttle_duration_sec=1.0)
            return
        index = {n: i for i, n in enumerate(self.names)}
        unknown = [n for n in msg.name if n not in index]
        values = np.asarray(msg.position, dtype=float)
        if unknown or len(msg.name) != len(values) or not np.all(np.isfinite(values)):
            why = (f"unknown joints {unknown[:3]}" if unknown else
                   "names and positions differ in length" if len(msg.name) != len(values) else "non-finite position")
            self.get_logger().warn(f"posture target dropped: {why}", throttle_duration_sec=1.0)
            return
        q_ref = self.ctrl.q_posture.copy()
        q_ref[[index[n] for n in msg.name]] = values
        self.ctrl.set_posture_reference(q_ref)

    def on_com_target(self, msg: PointStamped) -> None:
        """Shift the CoM reference (m, world) by a minimum-jerk move over dcm.com_ramp_time."""
        target = np.array([msg.point.x, msg.point.y, msg.point.z])
        if not np.all(np.isfinite(target)) or not self.handover.took_over:
            self.get_logger().warn("com target dropped: non-finite, or the controller is not active yet")
            return
        self.ctrl.set_com_target(target, self.last_t)

    # ------------------------------------------------------------------ one tick
    def _state(self, js: JointState, odom: Odometry) -> tuple[np.ndarray, np.ndarray] | None:
        try:
            q, v, _ = messages.robot_state(odom, js, self.joint_order)
        except ValueError as err:
            self.get_logger().warn(str(err), throttle_duration_sec=2.0)
            return None
        return q, v

    def on_tick(self, stamp_ns: int, js: JointState, odom: Odometry) -> None:
        """One tick: the joint state and the base estimate of one stamp (`stamp_ns`; one of them may
        be its topic's previous message, held for a lost one)."""
        t = stamp_ns * 1e-9
        self.last_t = t
        state = self._state(js, odom)
        if state is None:
            return
        self.walk.tick(self.ctrl, t, self.handover.will_control(self.ctrl, t))
        try:
            command = self.handover.command(self.ctrl, *state, t)
        except ValueError as err:     # malformed state: say so, send nothing for it
            self.get_logger().warn(f"bad state: {err}", throttle_duration_sec=1.0)
            return
        if command.error:
            self.get_logger().error(command.error, throttle_duration_sec=1.0)
        if command.event:
            self.get_logger().info(command.event)
        if command.result is None:
            return      # the comms manager holds the joints until we first take over
        cmd = JointState()
        cmd.header.stamp = time_from_ns(stamp_ns)
        cmd.name = self.names
        cmd.effort = command.result.tau.tolist()
        self.pub_effort.publish(cmd)
        self.publish_status(cmd.header.stamp, command.result)

    def publish_status(self, stamp, res) -> None:
        s = ControllerStatus()
        s.header.stamp = stamp
        s.header.frame_id = names.WORLD_FRAME
        s.active, s.fallback = bool(res.active), bool(res.fallback)
        s.qp_status, s.message = res.qp_status, res.message
        s.solve_time = float(res.solve_time)
        s.max_constraint_violation = float(res.max_violation) if np.isfinite(res.max_violation) else 1e30
        s.contacts = list(res.wrenches)
        for c in s.contacts:
            w = Wrench()
            fill_wrench(w, res.wrenches[c][:3], res.wrenches[c][3:])
            s.desired_wrenches.append(w)
            s.friction.append(float(res.friction[c]))
        for field, value in (("com", res.com), ("dcm", res.dcm), ("com_reference", res.com_ref),
                             ("dcm_reference", res.dcm_ref), ("vrp_reference", res.vrp_ref), ("vrp", res.vrp)):
            fill_vector(getattr(s, field), value)
        self.pub_status.publish(s)


def main(argv: list[str] | None = None) -> int:
    return run_node(NODE, MomentumControllerNode, argv)


if __name__ == "__main__":
    sys.exit(main())

"""motion_manager: the thesis's Motion Manager (3.2.1, Table 3.1, 4.3.2) as a ROS 2 node.

A thin adapter around escher_core.motion.MotionManager. Ticks on /joint_states (at most
`update_rate` per s of sim time), with /pelvis/odom, through the Pinocchio model for the DCM,
support polygon and palm speeds.

Services:  ~/set_behavior (escher_interfaces/SetBehavior), ~/set_contact (SetContact),
           ~/suspend_slip_safeguard (std_srvs/SetBool: true suspends, false resumes)
Published (reliable, transient-local, on change):
           ~/state (MotionState), ~/contact_set (ContactSet: contacts + loading weights the
           controller may use; empty in joint hold), ~/hand_wrench (HandWrenchSetpoint, one per hand,
           palm contact frame), ~/hand_task_weights (ContactSet type: names left_hand/right_hand,
           hand task weight scales in [0, 1]), ~/controller_active (std_msgs/Bool: false = joint hold)
Subscribed: /joint_states (sensor_msgs/JointState), /pelvis/odom (nav_msgs/Odometry, REP 105)
Parameters: config/motion_manager.yaml (use_sim_time defaults to true).
"""
from __future__ import annotations

import sys
import threading
from pathlib import Path

import rclpy
from escher_interfaces.msg import ContactSet, HandWrenchSetpoint, MotionState
from escher_interfaces.srv import SetBehavior, SetContact
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Bool
from std_srvs.srv import SetBool

from escher_core import messages
from escher_core.motion import HANDS, MotionConfig, MotionManager
from escher_core.motion.config import PARAMETER_NAMES
from escher_ros.intake import IntakeThread, TakenByCaller, serialized, taken_by_intake
from escher_ros.node_main import run_node

SENSOR_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10)


def latched(depth: int = 1) -> QoSProfile:
    return QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=depth,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def to_time_msg(t: float):
    from builtin_interfaces.msg import Time
    ns = int(round(t * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


class MotionManagerNode(Node):
    def __init__(self, **kwargs) -> None:
        super().__init__("motion_manager", **kwargs)
        defaults = MotionConfig()
        for name in PARAMETER_NAMES:
            self.declare_parameter(name, getattr(defaults, name))
        self.declare_parameter("update_rate", 200.0)
        self.declare_parameter("urdf", "")
        values = {n: self.get_parameter(n).value for n in PARAMETER_NAMES}
        for n, v in values.items():     # ints from a YAML file (e.g. 15) are fine where floats are meant
            if isinstance(getattr(defaults, n), float) and isinstance(v, int) and not isinstance(v, bool):
                values[n] = float(v)
        self.config = MotionConfig.from_mapping(values)
        rate = float(self.get_parameter("update_rate").value)
        if not rate > 0.0:
            raise ValueError(f"update_rate must be > 0 Hz, got {rate}")
        self.update_period = 1.0 / rate
        self.core = MotionManager(self.config)
        self.kinematics = self._load_kinematics(str(self.get_parameter("urdf").value))

        self.pub_state = self.create_publisher(MotionState, "~/state", latched())
        self.pub_contacts = self.create_publisher(ContactSet, "~/contact_set", latched())
        self.pub_wrench = self.create_publisher(HandWrenchSetpoint, "~/hand_wrench", latched(len(HANDS)))
        self.pub_task = self.create_publisher(ContactSet, "~/hand_task_weights", latched())
        self.pub_active = self.create_publisher(Bool, "~/controller_active", latched())
        # the 1 kHz sensors are taken on the intake thread, which runs the tick (escher_ros.intake:
        # no executor cost per message); the services run in the executor, under the same lock
        self.lock = threading.Lock()
        direct = TakenByCaller()
        sensors = [self.create_subscription(JointState, "/joint_states", taken_by_intake, SENSOR_QOS,
                                            callback_group=direct),
                   self.create_subscription(Odometry, "/pelvis/odom", taken_by_intake, SENSOR_QOS,
                                            callback_group=direct)]
        self.intake = IntakeThread(self, sensors, serialized(self.lock, self.on_sensor),
                                   name="motion manager tick", raw=lambda _topic: True,
                                   consequence="the state machines no longer see the robot")
        self.create_service(SetBehavior, "~/set_behavior", serialized(self.lock, self.on_set_behavior))
        self.create_service(SetContact, "~/set_contact", serialized(self.lock, self.on_set_contact))
        self.create_service(SetBool, "~/suspend_slip_safeguard", serialized(self.lock, self.on_suspend))
        self.odom: Odometry | None = None
        self.odom_data: bytes | None = None   # newer odometry, serialized, not yet needed by a tick
        self.last_tick: float | None = None
        self._last = {}
        self.publish(force=True)
        self.intake.start()
        self.get_logger().info(f"motion manager up in {self.core.behavior}; "
                               f"{'kinematics from ' + str(self.kinematics.model.urdf_path) if self.kinematics else 'NO robot model: stand and multi-contact are refused'}")

    def destroy_node(self) -> None:
        self.intake.stop()
        super().destroy_node()

    def _load_kinematics(self, urdf: str):
        try:
            from escher_core.model import RobotModel
            from escher_core.motion.kinematics import MotionKinematics
            return MotionKinematics(RobotModel(Path(urdf)) if urdf else RobotModel())
        except (FileNotFoundError, ValueError, ImportError) as err:
            self.get_logger().error(f"robot model unavailable ({err}); without a state estimate the "
                                    "motion manager refuses stand and multi-contact")
            return None

    # ------------------------------------------------------------------ inputs
    def on_sensor(self, topic: str, data: bytes) -> None:
        """Serialized sensor messages (1 kHz): only the joint states of a due tick (update_rate)
        and the odometry it uses are deserialized."""
        if topic != "/joint_states":
            self.odom_data = data
            return
        if not self.due(messages.cdr_header_stamp_nanoseconds(data) * 1e-9):
            return
        if self.odom_data is not None:
            self.on_odom(deserialize_message(self.odom_data, Odometry))
            self.odom_data = None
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
        if self.kinematics is not None and self.odom is not None:
            if abs(messages.stamp_seconds(self.odom) - t) <= self.config.state_timeout:
                try:
                    q, v, _ = messages.robot_configuration(self.odom, msg, self.kinematics.joint_names)
                    inputs = self.kinematics.inputs(q, v)
                except ValueError as err:
                    self.get_logger().warn(f"state estimate skipped: {err}", throttle_duration_sec=2.0)
        out = self.core.tick(t, inputs)
        for event in out.events:
            if "slip" in event or "fall" in event or "estimate" in event:
                self.get_logger().warn(event)
            else:
                self.get_logger().info(event)
        self.publish()

    # ------------------------------------------------------------------ services
    def on_set_behavior(self, request, response):
        response.success, response.message = self.core.request_behavior(request.behavior)
        response.behavior = self.core.behavior
        self._log_request(f"set_behavior({request.behavior!r})", response.success, response.message)
        self.publish()
        return response

    def on_set_contact(self, request, response):
        response.success, response.message = self.core.set_contact(
            request.hand, bool(request.in_contact), float(request.normal_force))
        self._log_request(f"set_contact({request.hand!r}, {request.in_contact}, {request.normal_force})",
                          response.success, response.message)
        self.publish()
        return response

    def on_suspend(self, request, response):
        response.success, response.message = self.core.suspend_slip_safeguard(bool(request.data), by="service")
        self._log_request(f"suspend_slip_safeguard({request.data})", response.success, response.message)
        self.publish()
        return response

    def _log_request(self, what: str, success: bool, message: str) -> None:
        # rclpy forbids two severities from one call site: two calls
        if success:
            self.get_logger().info(f"{what}: ok: {message}")
        else:
            self.get_logger().warn(f"{what}: refused: {message}")

    # ------------------------------------------------------------------ outputs
    def _changed(self, key: str, value, force: bool) -> bool:
        if force or self._last.get(key) != value:
            self._last[key] = value
            return True
        return False

    def publish(self, force: bool = False) -> None:
        out = self.core.output()
        stamp = to_time_msg(out.t) if out.t is not None else self.get_clock().now().to_msg()
        hands = out.hand_contacts
        state_key = (out.behavior, out.locomotion, out.manipulation, out.attention,
                     tuple(sorted(hands.items())), out.message)
        if self._changed("state", state_key, force):
            msg = MotionState()
            msg.header.stamp = stamp
            msg.behavior, msg.locomotion = out.behavior, out.locomotion
            msg.manipulation, msg.attention = out.manipulation, out.attention
            msg.contacts = list(hands)
            msg.contact_weights = [float(w) for w in hands.values()]
            msg.message = out.message
            self.pub_state.publish(msg)
        if self._changed("contacts", tuple(out.contacts.items()), force):
            msg = ContactSet()
            msg.header.stamp = stamp
            msg.names = list(out.contacts)
            msg.weights = [float(w) for w in out.contacts.values()]
            self.pub_contacts.publish(msg)
        wrench_key = tuple((s.normal_force, s.weight) for s in out.hands.values())
        if self._changed("wrench", wrench_key, force):
            for hand, s in out.hands.items():
                msg = HandWrenchSetpoint()
                msg.header.stamp = stamp
                msg.header.frame_id = f"{hand[0]}_palm"
                msg.hand = hand
                msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z = s.force
                msg.weight = float(s.weight)
                self.pub_wrench.publish(msg)
        task_key = tuple(s.task_weight for s in out.hands.values())
        if self._changed("task", task_key, force):
            msg = ContactSet()
            msg.header.stamp = stamp
            msg.names = [f"{h}_hand" for h in out.hands]
            msg.weights = [float(s.task_weight) for s in out.hands.values()]
            self.pub_task.publish(msg)
        if self._changed("active", out.controller_active, force):
            self.pub_active.publish(Bool(data=bool(out.controller_active)))


def _sim_time_given(argv: list[str]) -> bool:
    """Whether use_sim_time is set on the command line or in a --params-file given there."""
    for i, arg in enumerate(argv):
        if "use_sim_time" in arg:
            return True
        if arg == "--params-file" and i + 1 < len(argv):
            try:
                if "use_sim_time" in Path(argv[i + 1]).read_text():
                    return True
            except OSError:
                pass
    return False


def main(argv: list[str] | None = None) -> int:
    argv = list(argv if argv is not None else sys.argv)
    overrides = [] if _sim_time_given(argv) else [Parameter("use_sim_time", Parameter.Type.BOOL, True)]
    return run_node("motion_manager", lambda: MotionManagerNode(parameter_overrides=overrides), argv)


if __name__ == "__main__":
    sys.exit(main())

"""state_estimator: the robot's floating base from its own sensors (issue 15), as a ROS 2 node.

A thin adapter around escher_core.state.BaseStateEstimator: a kinematic-inertial EKF (IMU
propagation, leg-kinematics updates of the feet in contact; Bloesch et al. 2012 with the flat
feet of Rotella et al. 2014). Each sensor sample (the messages of one stamp) gives one estimate,
published with that stamp: in lockstep the controller answers a tick once it has it. A lost
sensor message is filled from its topic's previous one (escher_core.stamps); an IMU that repeats
one reading for `stale_after` s (frozen, or silent and held) is stale (escher_core.state.imu_watch)
and the filter runs on leg odometry until it reads a new value (issue 18).

Names: escher_core.topics (relative). It reads what the robot's hardware publishes and the motion
manager's plan, nothing of the simulator.
Subscribed:
  joint_states                    sensor_msgs/JointState (the encoders' angles, by name)
  left_ankle_ft/wrench, right_ankle_ft/wrench   geometry_msgs/WrenchStamped (contact detection)
  pelvis_imu/imu                  sensor_msgs/Imu (specific force and rate; its own orientation unused)
  motion_manager/contact_set      escher_interfaces/ContactSet (transient local): a foot the plan
                                  leaves out is no anchor (a set naming no foot is ignored)
Published:
  pelvis/odom                     nav_msgs/Odometry, REP 105: pose of `pelvis` in `world` with the
                                  6x6 covariance (position, rotation about the world axes), twist
                                  in `pelvis` with its covariance; none before the start (the robot
                                  standing still on both flat feet)
Parameters: config/state_estimator.yaml (the start pose, the filter's noise model, contact forces).
"""
from __future__ import annotations

import sys

import numpy as np
from escher_interfaces.msg import ContactSet
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Header

from escher_core import messages, topics
from escher_core.model import names
from escher_core.stamps import StampGroups
from escher_core.state import BaseEstimate, BaseStateEstimator, EstimatorConfig
from escher_core.state.imu_watch import ImuWatch
from escher_ros.conversions import fill_quaternion, fill_vector, time_from_ns
from escher_ros.log_throttle import LogThrottle
from escher_ros.intake import CallbackFirstLock, IntakeThread, TakenByCaller, serialized, taken_by_intake
from escher_ros.node_main import run_node
from escher_ros.parameters import NodeParameters

NODE = topics.STATE_ESTIMATOR
# deep: while the robot is in joint hold the comms manager runs ahead, and every sample counts
SENSOR_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=1000)
ODOM_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=100)
LATCHED = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=1,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
# the role of each sensor topic in a sample (an ankle's role is its foot contact)
INPUTS = {topics.JOINT_STATES: ("joints", JointState), topics.IMU: ("imu", Imu),
          **{topic: (foot, WrenchStamped) for foot, topic in topics.ANKLE_FT.items()}}
HORIZON_NS = 20_000_000   # a sample with a missing message is given up 20 ms of newer data later


class StateEstimatorNode(Node):
    def __init__(self) -> None:
        super().__init__(NODE)
        p = NodeParameters(self).values
        self.estimator = BaseStateEstimator(EstimatorConfig.from_parameters(p), initial_xy=p["initial_xy"],
                                            initial_yaw=p["initial_yaw"], ground_height=p["ground_height"])
        self.joint_order = messages.JointOrder(self.estimator.kin.model.joint_names)
        self.contact_set: frozenset[str] | None = None
        self.lock = CallbackFirstLock()
        direct = TakenByCaller()
        subs = [self.create_subscription(msg_type, topic, taken_by_intake, SENSOR_QOS, callback_group=direct)
                for topic, (_, msg_type) in INPUTS.items()]
        self.roles = {sub.topic_name: INPUTS[topic][0] for sub, topic in zip(subs, INPUTS)}
        # a lost or silent sensor message is filled from its topic's previous one once every topic
        # the sample has got is newer (issue 18: in lockstep nothing newer comes while it waits)
        self.samples = StampGroups(self.roles.values(), HORIZON_NS, hold="sample")
        self.stale_after_ns = int(self.estimator.config.stale_after * 1e9)
        self.topic_of = {role: topic for topic, role in self.roles.items()}
        self.imu_watch = ImuWatch(self.estimator.config.stale_after)   # a frozen or silent IMU repeats one reading
        self.throttle = LogThrottle(0.5)               # s of sim time between two warnings of one kind
        self.pub_odom = self.create_publisher(Odometry, topics.ODOMETRY, ODOM_QOS)
        self.msg = Odometry(header=Header(frame_id=names.WORLD_FRAME), child_frame_id=names.BASE_FRAME)
        self.create_subscription(ContactSet, topics.CONTACT_SET, serialized(self.lock, self.on_contact_set), LATCHED)
        self.intake = IntakeThread(self, subs, self.on_message, lock=self.lock,
                                   name="state estimator tick", consequence="no more base estimates")
        self.intake.start()
        self.get_logger().info(f"state estimator ready: the base estimate starts once the robot stands still "
                               f"on both feet, at x, y = {list(p['initial_xy'])} m, yaw {p['initial_yaw']} rad")

    def destroy_node(self) -> None:
        self.intake.stop()
        super().destroy_node()

    def on_contact_set(self, msg: ContactSet) -> None:
        self.contact_set = frozenset(msg.names)

    def on_message(self, topic: str, msg) -> None:
        for stamp_ns, parts in self.samples.add(self.roles[topic], messages.stamp_nanoseconds(msg), msg):
            self.on_sample(stamp_ns, parts)

    def on_sample(self, stamp_ns: int, parts: dict) -> None:
        """One estimate from the messages of one stamp; a malformed sample is skipped with a warning;
        a topic held (its previous message standing in) for more than stale_after is named."""
        for role, since in self.samples.held_since.items():
            if since is not None and stamp_ns - since > self.stale_after_ns and self.throttle.allow(role, stamp_ns):
                self.get_logger().warn(f"{self.topic_of[role]} stale for {(stamp_ns - since) * 1e-9:.3f} s: its last "
                                       "message stands in")
        was_started = self.estimator.started
        try:
            q, qd, _ = self.joint_order.arrays(parts["joints"])
            f, w, _ = messages.imu(parts["imu"])
            stale = self.imu_stale(stamp_ns, f, w) and was_started
            normal = {foot: parts[foot].wrench.force.z for foot in names.FEET}
            estimate = self.estimator.step(stamp_ns * 1e-9, f, w, q, normal, self.contact_set,
                                           joint_velocities=qd, imu_stale=stale)
        except ValueError as err:
            if self.throttle.allow("skipped", stamp_ns):
                self.get_logger().warn(f"sensor sample skipped: {err}")
            return
        if estimate is None:
            if self.throttle.allow("waiting", stamp_ns):
                self.get_logger().info("waiting for the robot to stand still on both feet")
            return
        if not was_started:
            self.get_logger().info(f"base estimate started at t = {stamp_ns * 1e-9:.3f} s")
        self.publish(stamp_ns, estimate)

    def imu_stale(self, stamp_ns: int, f: np.ndarray, w: np.ndarray) -> bool:
        """True once the IMU has repeated one reading for more than stale_after (core ImuWatch: a
        frozen sensor, or a silent one whose last message stands in); the filter then runs on leg
        odometry, and says so."""
        t = stamp_ns * 1e-9
        stale = self.imu_watch.stale(t, f, w)
        if stale and self.throttle.allow("imu_repeats", stamp_ns):
            self.get_logger().warn(f"{self.topic_of['imu']} repeats one reading for "
                                   f"{self.imu_watch.repeated_for(t):.3f} s (frozen or silent): the estimate "
                                   "runs on the leg odometry (no acceleration, the rate and velocity from the "
                                   "stance soles)")
        return stale

    def publish(self, stamp_ns: int, e: BaseEstimate) -> None:
        m = self.msg
        m.header.stamp = time_from_ns(stamp_ns)
        fill_vector(m.pose.pose.position, e.position)
        fill_quaternion(m.pose.pose.orientation, e.orientation)
        m.pose.covariance = np.ascontiguousarray(e.pose_covariance, dtype=float).reshape(36)
        fill_vector(m.twist.twist.linear, e.linear_velocity)
        fill_vector(m.twist.twist.angular, e.angular_velocity)
        m.twist.covariance = np.ascontiguousarray(e.twist_covariance, dtype=float).reshape(36)
        self.pub_odom.publish(m)


def main(argv: list[str] | None = None) -> int:
    return run_node(NODE, StateEstimatorNode, argv)


if __name__ == "__main__":
    sys.exit(main())

"""robot_state_publisher: the robot model and its frames, as ROS 2's robot_state_publisher gives them.

Publishes robot_description (std_msgs/String, latched: the URDF text), tf_static (tf2_msgs/
TFMessage, latched: every fixed joint, parent link -> child link) and, at `publish_frequency` Hz of
sim time, tf: every moving joint at the newest joint state, and world -> pelvis from the newest
base estimate (pelvis/odom), each stamped with the message it comes from. Every frame is a URDF
link (escher_core.model.kinematic_tree computes the transforms). Names: escher_core.topics
(relative: a graph under /r1 has /r1/tf); parameters: config/robot_state_publisher.yaml.

Cost: the 1 kHz inputs are depth-1 subscriptions the executor never runs (escher_ros.intake); the
timer takes the newest of each, so a tick costs one deserialization per input and one TFMessage.
"""
from __future__ import annotations

import sys
from pathlib import Path

from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

from escher_core import paths, topics
from escher_core.model.kinematic_tree import KinematicTree
from escher_ros.conversions import fill_quaternion, fill_vector
from escher_ros.intake import TakenByCaller, take_newest, taken_by_intake
from escher_ros.node_main import run_node
from escher_ros.parameters import NodeParameters

NODE = topics.ROBOT_STATE_PUBLISHER
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
NEWEST = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)
TF_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)   # tf2_ros's default


def urdf_path(value: str) -> Path:
    """The urdf parameter: a file of the package's robot description folder, or a path."""
    path = Path(value) if "/" in value else paths.robot_description(value)
    if not path.is_file():
        raise FileNotFoundError(f"parameter urdf = {value!r}: no URDF at {path}")
    return path


def transform(parent: str, child: str, xyz=None, quat=None) -> TransformStamped:
    msg = TransformStamped(child_frame_id=child)
    msg.header.frame_id = parent
    if xyz is not None:
        fill_vector(msg.transform.translation, xyz)
        fill_quaternion(msg.transform.rotation, quat)
    return msg


class RobotStatePublisher(Node):
    def __init__(self) -> None:
        super().__init__(NODE)
        p = NodeParameters(self).values
        path = urdf_path(p["urdf"])
        text = path.read_text()
        self.tree = KinematicTree(text)
        self.create_publisher(String, topics.ROBOT_DESCRIPTION, LATCHED).publish(String(data=text))
        self.pub_static = self.create_publisher(TFMessage, topics.TF_STATIC, LATCHED)
        self.pub_static.publish(TFMessage(transforms=[transform(parent, child, xyz, quat) for parent, child, xyz, quat
                                                      in self.tree.static_transforms()]))
        self.pub_tf = self.create_publisher(TFMessage, topics.TF, TF_QOS)
        self.joint_tfs = [transform(j.parent, j.child, j.xyz, j.quat) for j in self.tree.moving]
        self.base_tf: TransformStamped | None = None
        direct = TakenByCaller()
        self.joints_sub = self.create_subscription(JointState, topics.JOINT_STATES, taken_by_intake, NEWEST,
                                                   callback_group=direct)
        self.odom_sub = self.create_subscription(Odometry, topics.ODOMETRY, taken_by_intake, NEWEST,
                                                 callback_group=direct)
        self.order: list[int] | None = None
        self.names: list[str] = []
        self.last_stamp = (-1, -1)
        self.create_timer(1.0 / p["publish_frequency"], self.publish)
        self.get_logger().info(f"{self.tree.name} from {path}: {len(self.tree.links)} links, "
                               f"{len(self.tree.fixed)} on tf_static; tf at {p['publish_frequency']:.0f} Hz")

    def positions(self, js: JointState):
        """The moving joints' positions (tree order) of a joint state; None if one is missing."""
        if self.order is None or list(js.name) != self.names:
            index = {n: i for i, n in enumerate(js.name)}
            missing = [n for n in self.tree.moving_names if n not in index]
            if missing or len(js.position) != len(js.name):
                self.get_logger().warn(f"joint state dropped: lacks {missing[:3]} or its positions",
                                       throttle_duration_sec=5.0)
                return None
            self.names, self.order = list(js.name), [index[n] for n in self.tree.moving_names]
        return [js.position[i] for i in self.order]

    def publish(self) -> None:
        odom = take_newest(self.odom_sub)
        if odom is not None:
            if self.base_tf is None:
                self.base_tf = transform(odom.header.frame_id, odom.child_frame_id)
            self.base_tf.header.stamp = odom.header.stamp
            pose = odom.pose.pose
            t = self.base_tf.transform
            t.translation.x, t.translation.y, t.translation.z = pose.position.x, pose.position.y, pose.position.z
            t.rotation = pose.orientation
        js = take_newest(self.joints_sub)
        if js is None or (js.header.stamp.sec, js.header.stamp.nanosec) <= self.last_stamp:
            return
        positions = self.positions(js)
        if positions is None:
            return
        self.last_stamp = (js.header.stamp.sec, js.header.stamp.nanosec)
        _, quats = self.tree.moving_transforms(positions)
        for msg, quat in zip(self.joint_tfs, quats.tolist()):
            msg.header.stamp = js.header.stamp
            r = msg.transform.rotation
            r.x, r.y, r.z, r.w = quat
        out = self.joint_tfs if self.base_tf is None else [self.base_tf, *self.joint_tfs]
        self.pub_tf.publish(TFMessage(transforms=out))


def main(argv: list[str] | None = None) -> int:
    return run_node(NODE, RobotStatePublisher, argv)


if __name__ == "__main__":
    sys.exit(main())

"""live_view: the robot in 3D in a web page (escher_core.view.live_scene, viser), updating while the
graph runs: the links from robot_description, joint_states and pelvis/odom (the base estimate),
the controller's desired contact forces as arrows at the contact frames, the friction cone of
each hand in contact (the controller's mu), the CoM and DCM, and the support region. Names:
escher_core.topics; parameters: config/live_view.yaml. Open http://127.0.0.1:8080 (the log says
the port).

The 1 kHz inputs are depth-1 subscriptions the executor never runs (escher_ros.intake); a wall-clock
timer takes the newest of each and redraws.
"""
from __future__ import annotations

import sys

from escher_interfaces.msg import ControllerStatus
from geometry_msgs.msg import PolygonStamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from escher_core import topics
from escher_core.model import names
from escher_ros.intake import TakenByCaller, take_newest, taken_by_intake
from escher_ros.node_main import run_node
from escher_ros.parameters import NodeParameters

NODE = topics.LIVE_VIEW
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
NEWEST = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE)


def xyz(v) -> tuple[float, float, float]:
    return v.x, v.y, v.z


class LiveView(Node):
    def __init__(self) -> None:
        super().__init__(NODE)
        self.p = NodeParameters(self).values
        self.scene = None
        direct = TakenByCaller()
        self.joints_sub = self.create_subscription(JointState, topics.JOINT_STATES, taken_by_intake, NEWEST,
                                                   callback_group=direct)
        self.odom_sub = self.create_subscription(Odometry, topics.ODOMETRY, taken_by_intake, NEWEST,
                                                 callback_group=direct)
        self.status_sub = self.create_subscription(ControllerStatus, topics.CONTROLLER_STATUS, taken_by_intake,
                                                   NEWEST, callback_group=direct)
        self.create_subscription(String, topics.ROBOT_DESCRIPTION, self.on_description, LATCHED)
        self.create_subscription(PolygonStamped, topics.SUPPORT_REGION, self.on_support_region, LATCHED)
        self.base = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
        self.support = None
        self.create_timer(1.0 / self.p["rate"], self.redraw)
        self.get_logger().info(f"waiting for {self.resolve_topic_name(topics.ROBOT_DESCRIPTION)}")

    def on_description(self, msg: String) -> None:
        if self.scene is not None:
            return
        from escher_core.view.live_scene import LiveScene
        self.scene = LiveScene(msg.data, self.p["host"], self.p["port"])
        self.get_logger().info(f"live view of {self.scene.tree.name} at http://{self.p['host']}:{self.scene.port}")

    def on_support_region(self, msg: PolygonStamped) -> None:
        self.support = [xyz(p) for p in msg.polygon.points]

    def redraw(self) -> None:
        if self.scene is None:
            return
        odom = take_newest(self.odom_sub)
        if odom is not None:
            pose = odom.pose.pose
            self.base = (xyz(pose.position), (pose.orientation.x, pose.orientation.y, pose.orientation.z,
                                              pose.orientation.w))
        js = take_newest(self.joints_sub)
        if js is not None and len(js.position) == len(js.name):
            self.scene.set_robot(js.name, js.position, *self.base)
        status = take_newest(self.status_sub)
        if status is not None:
            self.draw_status(status)
        if self.support is not None:
            self.scene.set_support_region(self.support)
            self.support = None

    def draw_status(self, status: ControllerStatus) -> None:
        """Desired contact forces (contact frame -> world) at the contact frames, the cone of a hand
        in contact, the CoM and DCM."""
        cone = None
        for contact, wrench, mu in zip(status.contacts, status.desired_wrenches, status.friction):
            frame = names.CONTACT_FRAMES.get(contact)
            placed = self.scene.in_world(frame, vector=xyz(wrench.force)) if frame else None
            if placed is None:
                continue
            self.scene.set_force(contact, *placed)
            if contact in names.HANDS:
                cone = (placed[0], self.scene.in_world(frame, vector=(0.0, 0.0, 1.0))[1], mu)
        for contact in set(self.scene.arrows) - set(status.contacts):
            self.scene.set_force(contact, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
        self.scene.set_friction_cone(*(cone or (None, None, None)))
        self.scene.set_point("com", xyz(status.com))
        self.scene.set_point("dcm", xyz(status.dcm))

    def destroy_node(self) -> None:
        if self.scene is not None:
            self.scene.close()
        super().destroy_node()


def main(argv: list[str] | None = None) -> int:
    return run_node(NODE, LiveView, argv)


if __name__ == "__main__":
    sys.exit(main())

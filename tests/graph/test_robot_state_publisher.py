"""robot_state_publisher over DDS: /robot_description, /tf_static and /tf let a consumer place any
link; the right palm composed from world through the tree lies where the simulator has it."""
from __future__ import annotations

import numpy as np
import pytest
from geometry_msgs.msg import PoseStamped
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

from escher_core import messages, paths, topics
from escher_core.model import names
from escher_core.model.kinematic_tree import KinematicTree, quat_multiply, quat_rotate
from escher_core.rotations import quat_to_matrix
from tests.graph.support import NodeProcess, Probe, domain

pytestmark = pytest.mark.dds
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
RELIABLE = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
URDF = paths.robot_description("escher.urdf")
PALM = names.CONTACT_FRAMES[names.hand("right")]


def compose(transforms: dict, frame: str, target: str) -> tuple[np.ndarray, np.ndarray]:
    """Pose of `target` in `frame` from child -> (parent, xyz, quat) transforms (a tf lookup)."""
    xyz, quat = np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0])
    while target != frame:
        parent, t, q = transforms[target]
        xyz, quat = t + quat_rotate(q, xyz), quat_multiply(q, quat)
        target = parent
    return xyz, quat


def as_dict(msg: TFMessage) -> dict:
    out = {}
    for tf in msg.transforms:
        tr, r = tf.transform.translation, tf.transform.rotation
        out[tf.child_frame_id] = (tf.header.frame_id, np.array([tr.x, tr.y, tr.z]), np.array([r.x, r.y, r.z, r.w]))
    return out


def base_stamp(msg: TFMessage) -> int | None:
    return next((messages.stamp_nanoseconds(tf) for tf in msg.transforms if tf.child_frame_id == names.BASE_FRAME),
                None)


def matched(got: dict) -> list[tuple[TFMessage, PoseStamped]]:
    """(tree, true palm pose) pairs of one stamp, after the first 50 trees (standing settled)."""
    truth = {messages.stamp_nanoseconds(m): m for m in got["palm"]}
    return [(msg, truth[base_stamp(msg)]) for msg in got["moving"][50:] if base_stamp(msg) in truth]


@pytest.fixture(scope="module")
def received():
    d = domain("robot_state_publisher")
    got = {"description": [], "static": [], "moving": [], "palm": []}
    with NodeProcess("escher_comms.comms_manager", d, {"scenario": "standing"}), \
            NodeProcess("escher_state.state_estimator", d), \
            NodeProcess("escher_description.robot_state_publisher", d) as rsp, Probe(d) as probe:
        node = probe.node
        node.create_subscription(String, topics.ROBOT_DESCRIPTION, got["description"].append, LATCHED)
        node.create_subscription(TFMessage, topics.TF_STATIC, got["static"].append, LATCHED)
        node.create_subscription(TFMessage, topics.TF, got["moving"].append, RELIABLE)
        node.create_subscription(PoseStamped, topics.ground_truth_hand(names.hand("right"), "pose"),
                                 got["palm"].append, RELIABLE)
        # the tree's base is the state estimator's (its stamps); wait for 3 of them the ground truth also has
        assert probe.spin_until(lambda: len(got["moving"]) > 100 and got["static"] and len(matched(got)) >= 3,
                                180), rsp.output()
    return got


def test_the_description_and_static_frames_are_the_urdfs(received):
    assert received["description"][0].data == URDF.read_text()
    tree = KinematicTree.from_file(URDF)
    static = as_dict(received["static"][0])
    assert set(static) == {j.child for j in tree.fixed}
    for child, (parent, xyz, quat) in static.items():
        joint = next(j for j in tree.fixed if j.child == child)
        assert parent == joint.parent
        np.testing.assert_allclose(xyz, joint.xyz, atol=1e-12)
        np.testing.assert_allclose(quat, joint.quat, atol=1e-12)


def test_tf_names_only_urdf_links_at_100_hz_of_sim_time(received):
    links = set(KinematicTree.from_file(URDF).links)
    frames = {f for msg in received["moving"] for tf in msg.transforms for f in (tf.header.frame_id, tf.child_frame_id)}
    assert frames - links == {names.WORLD_FRAME}
    stamps = [messages.time_seconds(msg.transforms[-1].header.stamp) for msg in received["moving"]]
    period = np.median(np.diff(stamps))
    assert period == pytest.approx(0.01, abs=1.5e-3)


def test_the_right_palm_through_the_tree_is_where_the_simulator_has_it(received):
    """world -> pelvis (the base estimate) -> ... -> r_palm within 1 cm and 1 degree, standing."""
    static = as_dict(received["static"][0])
    checked = 0
    for msg, truth in matched(received):
        xyz, quat = compose({**static, **as_dict(msg)}, names.WORLD_FRAME, PALM)
        p, o = truth.pose.position, truth.pose.orientation
        assert np.linalg.norm(xyz - [p.x, p.y, p.z]) < 0.01
        relative = quat_to_matrix(quat).T @ quat_to_matrix([o.x, o.y, o.z, o.w])
        assert np.degrees(np.arccos(np.clip((np.trace(relative) - 1) / 2, -1, 1))) < 1.0
        checked += 1
    assert checked >= 3

"""The teleoperation rows of Table 3.1 over DDS (issue 13): Stand Cartesian Teleop moves the right
palm to a commanded pose, Look points the head at a commanded point, Freeze holds the posture while
the controller balances, Soft Stop moves the arms to the safe posture and ends in Stand. The nodes
as separate processes in the lockstep graph; the test measures on the simulator's ground truth
(the true base with the joint states, through the real model)."""
from __future__ import annotations

import math

import numpy as np
import pytest
import pinocchio as pin
from escher_interfaces.msg import MotionState
from geometry_msgs.msg import PointStamped, PoseStamped

from escher_bringup.client import LATCHED, GraphClient
from escher_bringup.commands.launch import start_pose
from escher_bringup.graph import Graph, NodeSpec
from escher_bringup.walk_watch import WalkWatch
from escher_core import topics
from escher_core.control.tasks.look import gaze_error
from escher_core.model.names import BASE_FRAME, CONTACT_FRAMES, HEAD_FRAME, WORLD_FRAME
from escher_core.model.postures import NOMINAL_STANCE, arm_posture
from escher_core.rotations import matrix_to_quat
from tests.graph.support import domain, ros_env

pytestmark = [pytest.mark.dds, pytest.mark.slow]
DOMAIN = domain("teleop")
ARM_UP = arm_posture("right", -0.7, -0.25, -1.2, 0.2)          # a joint teleop pose of the right arm
ARM_OTHER = arm_posture("right", 0.2, -0.4, -0.3, 0.0)


@pytest.fixture(scope="module")
def graph(tmp_path_factory):
    # a 10 s command timeout: on a loaded machine a node may stall over the default 1 s
    # ideal sensors: these measure the teleop and look tasks; on realistic the base estimate's error
    # adds to them (measured: palm 11.5 mm, gaze 2.83 deg against the 1 cm / 2 deg limits; issue 15)
    nodes = [NodeSpec(topics.COMMS_MANAGER, {"scenario": "standing", "command_timeout": 10.0, "sensors": "ideal"}),
             NodeSpec(topics.STATE_ESTIMATOR, start_pose("standing")),     # pelvis/odom (issue 15)
             NodeSpec(topics.MOMENTUM_CONTROLLER),
             NodeSpec(topics.MOTION_MANAGER)]
    with Graph(nodes, log_dir=tmp_path_factory.mktemp("logs"), env=ros_env(DOMAIN)) as g, \
            GraphClient("test_teleop", domain_id=DOMAIN) as client:
        watch = WalkWatch(client)
        states: list[MotionState] = []
        client.node.create_subscription(MotionState, topics.MOTION_STATE, states.append, LATCHED)
        assert client.spin_until(lambda: client.motion_state is not None, 120), g.log(topics.MOTION_MANAGER)
        client.request_behavior("stand")
        client.wait_sim(1.0)
        yield g, client, watch, states
        watch.close()


def frame(watch, name: str):
    """The true pose (position, rotation) of a model frame."""
    q, v = watch.true_state()
    watch.model.update_kinematics(q, v)
    return watch.model.frame_placement(name)


def joints(watch, names) -> np.ndarray:
    q, _ = watch.true_state()
    return np.array([q[7 + watch.model.joint_names.index(n)] for n in names])


def go(client, behavior: str) -> None:
    if client.motion_state.behavior != behavior:
        client.request_behavior(behavior)
    client.wait_sim(0.6)


def test_cartesian_teleop_brings_the_right_palm_to_the_commanded_pose(graph):
    g, client, watch, _ = graph
    go(client, "stand_cartesian_teleop")
    p, R = frame(watch, CONTACT_FRAMES["right_hand"])
    pb, Rb = frame(watch, BASE_FRAME)
    target_p = p + np.array([0.15, 0.05, 0.12])
    target_R = pin.rpy.rpyToMatrix(0.0, -0.3, 0.35) @ R
    msg = PoseStamped()
    msg.header.frame_id = BASE_FRAME                       # given in the pelvis frame
    local = Rb.T @ (target_p - pb)
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = (float(v) for v in local)
    qx, qy, qz, qw = matrix_to_quat(Rb.T @ target_R)
    msg.pose.orientation.x, msg.pose.orientation.y, msg.pose.orientation.z, msg.pose.orientation.w = qx, qy, qz, qw
    client.node.create_publisher(PoseStamped, topics.HAND_POSE_TARGET, 10).publish(msg)
    client.wait_sim(4.0)
    p, R = frame(watch, CONTACT_FRAMES["right_hand"])
    assert np.linalg.norm(p - target_p) <= 0.01, p - target_p
    assert math.degrees(np.linalg.norm(pin.log3(target_R @ R.T))) <= 3.0
    assert client.motion_state.behavior == "stand_cartesian_teleop"


def test_look_points_the_head_at_the_commanded_point(graph):
    g, client, watch, _ = graph
    go(client, "stand")
    head, _ = frame(watch, HEAD_FRAME)
    target = head + np.array([2.0, 1.2, -0.8])
    msg = PointStamped()
    msg.header.frame_id = WORLD_FRAME
    msg.point.x, msg.point.y, msg.point.z = (float(v) for v in target)
    client.node.create_publisher(PointStamped, topics.LOOK_AT, 10).publish(msg)
    client.wait_sim(2.5)
    p, R = frame(watch, HEAD_FRAME)
    assert math.degrees(np.linalg.norm(gaze_error(p, R, target))) <= 2.0
    start = math.degrees(np.linalg.norm(gaze_error(head, np.eye(3), target)))
    assert start > 30.0                                  # the head had far to turn


def test_freeze_holds_the_posture_and_keeps_balancing(graph):
    g, client, watch, states = graph
    go(client, "stand_manipulate")
    names = list(ARM_UP)
    client.move_posture({n: NOMINAL_STANCE[n] for n in names}, ARM_UP, 2.0)
    client.wait_sim(1.0)
    go(client, "freeze_manipulate")       # from stand_manipulate, freeze is reached through freeze_manipulate
    go(client, "freeze")
    frozen = joints(watch, names)
    pelvis0 = watch.true_pose()[0]
    client.move_posture(ARM_UP, ARM_OTHER, 1.0)         # joint teleop in freeze: not taken
    client.push(BASE_FRAME, [40.0, 0.0, 0.0], 0.1)      # the controller balances
    client.wait_sim(2.5)
    assert np.degrees(np.max(np.abs(joints(watch, names) - frozen))) <= 1.0
    assert np.degrees(np.max(np.abs(frozen - np.array([ARM_UP[n] for n in names])))) <= 2.0
    pelvis = watch.true_pose()
    assert pelvis[1] > 0.9 and math.hypot(pelvis[0].x - pelvis0.x, pelvis[0].y - pelvis0.y) < 0.05
    assert client.motion_state.behavior == "freeze"


def test_soft_stop_moves_the_arms_to_the_safe_posture_and_stands(graph):
    g, client, watch, states = graph
    go(client, "stand")
    go(client, "stand_manipulate")
    names = list(ARM_UP)
    client.move_posture({n: NOMINAL_STANCE[n] for n in names}, ARM_UP, 2.0)
    client.wait_sim(1.0)
    states.clear()
    client.request_behavior("soft_stop")
    assert client.spin_until(lambda: client.motion_state.behavior == "stand", 300)
    assert client.motion_state.code == MotionState.SOFT_STOP_DONE
    assert any(s.behavior == "soft_stop" for s in states)
    client.wait_sim(0.5)
    safe = np.array([NOMINAL_STANCE[n] for n in names])
    assert np.degrees(np.max(np.abs(joints(watch, names) - safe))) <= 2.0
    assert watch.true_pose()[1] > 0.9

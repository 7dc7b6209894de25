"""Stand-ins for the demo's publishers, for recorder measurements (tools/bag_durability.py).

    .venv/bin/python tools/bag_load.py sensors|others SECONDS [--ground-truth-rate HZ]

`sensors`: what the comms manager publishes (the five sensor topics at 1 kHz, the ground truth,
/clock at 100 Hz), with its message types, frame ids, 38 joints and QoS (reliable, keep-last
1000). `others`: the other nodes' topics: effort commands and controller status at 1 kHz
(reliable, keep-last 10, as the momentum controller), estimator progress at 50 Hz, a result at the
end, the latched motion state. Both wait until a recorder subscribed to every topic, then publish
for SECONDS of wall time at the rates given (all messages: a late tick is published late, never
skipped), header stamp = tick + 1 ms (0 would read as unstamped), wait until every message was
acknowledged, and print one JSON line (after a line "publishing" when the first tick starts): {"published": {topic: count}, "seconds", "all_acked"}.
Real messages over real DDS: only the values are made up (they do not matter to a recorder).
"""
from __future__ import annotations

import json
import sys
import time
import xml.etree.ElementTree as ET

import rclpy
from rclpy.duration import Duration
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from escher_core import paths, topics
from escher_core.model.names import ANKLE_FT_FRAMES, BASE_FRAME, FEET, HANDS, IMU_FRAME, WORLD_FRAME
from escher_ros.transport import use_escher_profile

RATE = 1000.0           # Hz: sensors, effort commands, controller status
CLOCK_EVERY = 10        # ticks per /clock (100 Hz, as the comms manager)
PROGRESS_EVERY = 20     # ticks per estimator progress (50 Hz)
SENSOR_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                        depth=1000)
CONTROLLER_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE,
                            history=HistoryPolicy.KEEP_LAST, depth=10)
LATCHED = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, depth=1,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


def actuated_joints() -> list[str]:
    """The robot's 38 actuated joint names, from the URDF (what the comms manager accepts)."""
    root = ET.parse(paths.robot_description("escher.urdf")).getroot()
    return [j.get("name") for j in root.iter("joint") if j.get("type") != "fixed"]


def sensor_streams(node, gt_every: int) -> list[tuple]:
    """(publisher, message, every n ticks, has a header) of the comms manager's topics."""
    from geometry_msgs.msg import PointStamped, Vector3Stamped, WrenchStamped
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import Imu, JointState
    from std_msgs.msg import Bool, Header

    joints = actuated_joints()
    n = len(joints)
    pub = lambda cls, name: node.create_publisher(cls, topics.absolute(name), SENSOR_QOS)  # noqa: E731
    streams = [
        (pub(Odometry, topics.ODOMETRY), Odometry(header=Header(frame_id=WORLD_FRAME),
                                                  child_frame_id=BASE_FRAME), 1, True),
        (pub(Imu, topics.IMU), Imu(header=Header(frame_id=IMU_FRAME)), 1, True),
        (pub(JointState, topics.JOINT_STATES),
         JointState(name=joints, position=[0.1] * n, velocity=[0.2] * n, effort=[0.3] * n), 1, True),
    ]
    for foot, name in topics.ANKLE_FT.items():
        streams.append((pub(WrenchStamped, name),
                        WrenchStamped(header=Header(frame_id=ANKLE_FT_FRAMES[foot])), 1, True))
    for hand in HANDS:
        streams += [
            (pub(WrenchStamped, topics.ground_truth_hand(hand, "wrench")), WrenchStamped(), gt_every, True),
            (pub(Vector3Stamped, topics.ground_truth_hand(hand, "slip_velocity")), Vector3Stamped(),
             gt_every, True),
            (pub(Bool, topics.ground_truth_hand(hand, "sliding")), Bool(), gt_every, False)]
    streams.append((pub(PointStamped, topics.GROUND_TRUTH_COM), PointStamped(), gt_every, True))
    return streams


def other_streams(node) -> list[tuple]:
    """(publisher, message, every n ticks, has a header) of the controller's and estimator's
    periodic topics."""
    from escher_interfaces.msg import ControllerStatus, FrictionEstimate
    from sensor_msgs.msg import JointState

    joints = actuated_joints()
    return [
        (node.create_publisher(JointState, topics.absolute(topics.EFFORT_COMMANDS), CONTROLLER_QOS),
         JointState(name=joints, effort=[0.01 * k for k in range(len(joints))]), 1, True),
        (node.create_publisher(ControllerStatus, topics.absolute(topics.CONTROLLER_STATUS),
                               CONTROLLER_QOS),
         ControllerStatus(active=True, qp_status="solved", contacts=list(FEET),
                          friction=[0.5, 0.5], solve_time=0.0004), 1, True),
        (node.create_publisher(FrictionEstimate, topics.absolute(topics.ESTIMATE_PROGRESS), 100),
         FrictionEstimate(hand=HANDS[1], state=FrictionEstimate.RUNNING, f_n=15.0, mu=0.1),
         PROGRESS_EVERY, True),
    ]


def stamp_of(tick: int):
    from builtin_interfaces.msg import Time
    sec, nsec = divmod((tick + 1) * 1_000_000, 1_000_000_000)
    return Time(sec=sec, nanosec=nsec)


def run(group: str, seconds: float, gt_rate: float) -> dict:
    from escher_interfaces.msg import FrictionEstimate, MotionState
    from rosgraph_msgs.msg import Clock

    use_escher_profile()   # as every escher node (escher_ros.node_main)
    rclpy.init()
    node = rclpy.create_node(f"bag_load_{group}")
    clock = result = None
    if group == "sensors":
        streams = sensor_streams(node, max(1, round(RATE / gt_rate)))
        clock = node.create_publisher(Clock, topics.CLOCK, SENSOR_QOS)
    else:
        streams = other_streams(node)
        result = node.create_publisher(FrictionEstimate, topics.absolute(topics.ESTIMATE_RESULT), LATCHED)
        state = node.create_publisher(MotionState, topics.absolute(topics.MOTION_STATE), LATCHED)
        state.publish(MotionState(behavior="stand", contacts=list(FEET)))
    counts = {p.topic_name: 0 for p, *_ in streams}
    if group == "others":
        counts[topics.absolute(topics.MOTION_STATE)] = 1
    publishers = [p for p, *_ in streams] + ([result] if result else [])
    t0 = time.monotonic()
    while any(p.get_subscription_count() < 1 for p in publishers):
        if time.monotonic() - t0 > 60:
            sys.exit(f"bag_load {group}: no recorder subscribed to every topic within 60 s")
        time.sleep(0.01)
    n = int(round(seconds * RATE))
    print("publishing", flush=True)
    start = time.perf_counter()
    for tick in range(n):
        due = start + tick / RATE
        while (left := due - time.perf_counter()) > 0:
            time.sleep(min(left, 0.0005))
        stamp = stamp_of(tick)
        if clock is not None and tick % CLOCK_EVERY == 0:
            clock.publish(Clock(clock=stamp))
        for pub, msg, every, has_header in streams:
            if tick % every == 0:
                if has_header:
                    msg.header.stamp = stamp
                pub.publish(msg)
                counts[pub.topic_name] += 1
    if result is not None:
        done = FrictionEstimate(hand=HANDS[1], state=FrictionEstimate.SUCCEEDED, mu_s=0.5)
        done.header.stamp = stamp_of(n)
        result.publish(done)
        counts[result.topic_name] = 1
    wall = time.perf_counter() - start
    acked = all(p.wait_for_all_acked(Duration(seconds=30)) for p in publishers)
    node.destroy_node()
    rclpy.shutdown()
    return {"published": counts, "seconds": wall, "all_acked": acked}


def main() -> int:
    if len(sys.argv) < 3 or sys.argv[1] not in ("sensors", "others"):
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    gt_rate = float(sys.argv[sys.argv.index("--ground-truth-rate") + 1]) \
        if "--ground-truth-rate" in sys.argv else 100.0
    print(json.dumps(run(sys.argv[1], float(sys.argv[2]), gt_rate)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

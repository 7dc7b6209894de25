"""Real ROS messages and the bags written from them, shared by the bag tests (no tests here).

Messages are rclpy's generated classes serialized by rclpy's typesupport, so the tests check that
the rosbags type store, built from the .msg files, agrees byte for byte with the compiled
interfaces. Topic names are the graph's (escher_core.topics), resolved as a bag stores them.
"""
from __future__ import annotations

from pathlib import Path

from builtin_interfaces.msg import Time
from escher_interfaces.msg import FrictionEstimate, MotionState
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.serialization import serialize_message
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import String

from escher_core import topics
from escher_core.bag import BagWriter, make_qos

JOINT_STATES, ODOM, IMU = (topics.absolute(t) for t in (topics.JOINT_STATES, topics.ODOMETRY, topics.IMU))
LEFT_FT, RIGHT_FT = topics.absolute(topics.LEFT_ANKLE_FT), topics.absolute(topics.RIGHT_ANKLE_FT)
MOTION_STATE, PROGRESS = topics.absolute(topics.MOTION_STATE), topics.absolute(topics.ESTIMATE_PROGRESS)
RESULT = topics.absolute(topics.ESTIMATE_RESULT)
LATCHED = make_qos(durability="transient_local", depth=1)


def stamp(t_ns: int) -> Time:
    return Time(sec=t_ns // 1_000_000_000, nanosec=t_ns % 1_000_000_000)


def joint_state(i: int, t_ns: int) -> JointState:
    return JointState(header=_header(t_ns), name=[f"j{k}" for k in range(38)],
                      position=[0.001 * i + k for k in range(38)], velocity=[-0.5 * i] * 38,
                      effort=[float(k) for k in range(38)])


def _header(t_ns: int):
    from std_msgs.msg import Header
    return Header(stamp=stamp(t_ns), frame_id="pelvis")


def wrench(t_ns: int, fz: float) -> WrenchStamped:
    m = WrenchStamped(header=_header(t_ns))
    m.wrench.force.x, m.wrench.force.z, m.wrench.torque.y = 1.5, fz, -0.25
    return m


def progress(t_ns: int, k: int) -> FrictionEstimate:
    return FrictionEstimate(header=_header(t_ns), hand="left_hand", state=FrictionEstimate.RUNNING,
                            f_t_desired=2.0 * k, f_n_desired=40.0, f_t=1.9 * k, f_n=39.5,
                            mu=1.9 * k / 39.5, mu_s=0.0, f_t_max=1.9 * k, f_n_at_max=39.5,
                            t_max=0.01 * k, elapsed=0.01 * k, slip_detected=False,
                            message=f"step {k}")


def sample_messages() -> list[tuple[str, str, object, list]]:
    """(topic, type, rclpy message, offered qos) covering std, sensor, nav and escher types."""
    odom = Odometry(header=_header(5), child_frame_id="pelvis")
    odom.pose.pose.position.z, odom.pose.pose.orientation.w = 1.02, 1.0
    odom.pose.covariance = [0.1 * k for k in range(36)]
    imu = Imu(header=_header(6))
    imu.linear_acceleration.z, imu.angular_velocity.x = 9.81, 0.003
    state = MotionState(header=_header(7), behavior="stand_manipulate", locomotion="stand",
                        manipulation="reach", attention="left_hand", contacts=["left_hand"],
                        contact_weights=[0.35], message="contact made")
    return [
        ("/note", "std_msgs/msg/String", String(data="héllo bag"), [make_qos()]),
        (JOINT_STATES, "sensor_msgs/msg/JointState", joint_state(3, 4), [make_qos()]),
        (LEFT_FT, "geometry_msgs/msg/WrenchStamped", wrench(8, 512.25),
         [make_qos()]),
        (IMU, "sensor_msgs/msg/Imu", imu, [make_qos()]),
        (ODOM, "nav_msgs/msg/Odometry", odom, [make_qos()]),
        (MOTION_STATE, "escher_interfaces/msg/MotionState", state, [LATCHED]),
        (PROGRESS, "escher_interfaces/msg/FrictionEstimate",
         progress(9, 3), [make_qos()]),
    ]


def write_sample(path: Path) -> list[tuple[str, str, object, bytes]]:
    """Writes sample_messages(); returns (topic, type, message, the CDR bytes written)."""
    written = []
    with BagWriter(path) as w:
        for topic, msgtype, _, qos in sample_messages():
            w.add_topic(topic, msgtype, qos)
        for k, (topic, msgtype, msg, _) in enumerate(sample_messages()):
            data = serialize_message(msg)  # CDR padding bytes are not zeroed: keep these bytes
            w.write_cdr(topic, 1_000_000_000 + k * 1_000_000, data)
            written.append((topic, msgtype, msg, data))
    return written


def big_bag(path: Path, n: int = 6000) -> Path:
    """A 1 kHz run with joint states and both ankle wrenches (several MCAP chunks)."""
    with BagWriter(path) as w:
        w.add_topic(JOINT_STATES, "sensor_msgs/msg/JointState", [make_qos()])
        w.add_topic(LEFT_FT, "geometry_msgs/msg/WrenchStamped", [make_qos()])
        w.add_topic(RIGHT_FT, "geometry_msgs/msg/WrenchStamped", [make_qos()])
        w.add_topic(PROGRESS, "escher_interfaces/msg/FrictionEstimate",
                    [make_qos()])
        for i in range(n):
            t = 2_000_000_000 + i * 1_000_000
            w.write_cdr(JOINT_STATES, t, serialize_message(joint_state(i, t)))
            w.write_cdr(LEFT_FT, t, serialize_message(wrench(t, 400.0 + i % 7)))
            w.write_cdr(RIGHT_FT, t, serialize_message(wrench(t, 380.0 - i % 5)))
            if i % 10 == 0:
                w.write_cdr(PROGRESS, t, serialize_message(progress(t, i // 10)))
    return path


def _damaged(src: Path, dst: Path, *, cut: int | None = None, flip: int | None = None) -> Path:
    data = bytearray((src / f"{src.name}.mcap").read_bytes())
    if cut is not None:
        data = data[:cut]
    if flip is not None:
        for i in range(flip, flip + 8):
            data[i] ^= 0xA5
    dst.write_bytes(bytes(data))
    return dst

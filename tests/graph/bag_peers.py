"""The publisher and the listener of tests/graph/test_bag_nodes.py, each run as its own process:

    python -m tests.graph.bag_peers publish N RATE [DEPTH] [--sim-clock] [--default-transport]
    python -m tests.graph.bag_peers listen N

Each prints one JSON line (no tests here).
"""
from __future__ import annotations

import json
import sys
import time

from escher_core import messages, topics
from escher_ros.conversions import time_from_ns


def _publish(n: int, rate: float, depth: int = 10, sim_clock: bool = False,
             escher_transport: bool = True) -> None:
    """A latched MotionState, then n JointStates at `rate` Hz (reliable, keep-last depth, the
    comms manager's sensor QoS by default) once the recorder subscribed. sim_clock: publish
    /clock = 1000 s + i / rate before message i and stamp the message with it (a lockstep sim).
    escher_transport: the escher nodes' DDS profile (escher_ros.transport), else Fast DDS's."""
    import rclpy
    from rclpy.duration import Duration
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from escher_interfaces.msg import MotionState
    from escher_ros.transport import use_escher_profile
    from sensor_msgs.msg import JointState

    if escher_transport:
        use_escher_profile()   # the DDS transport of the escher nodes it stands in for
    rclpy.init()
    node = rclpy.create_node("bag_test_publisher")
    latched = node.create_publisher(MotionState, topics.MOTION_STATE, QoSProfile(
        depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
    latched.publish(MotionState(behavior="stand"))
    pub = node.create_publisher(JointState, topics.JOINT_STATES,
                                QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE))
    t0 = time.monotonic()
    while pub.get_subscription_count() < 1:
        if time.monotonic() - t0 > 30:
            sys.exit(f"no subscriber on {pub.topic_name} within 30 s")
        time.sleep(0.01)
    from builtin_interfaces.msg import Time
    from rosgraph_msgs.msg import Clock
    clock_pub = node.create_publisher(Clock, topics.CLOCK, 10) if sim_clock else None
    if clock_pub is not None:  # the recorder's clock starts before the first message
        clock_pub.publish(Clock(clock=Time(sec=1000)))
        time.sleep(0.3)
    names = [f"j{k}" for k in range(38)]
    zeros = [0.0] * 38
    start_t = time.perf_counter()
    for i in range(n):
        due = start_t + i / rate
        while (left := due - time.perf_counter()) > 0:
            time.sleep(min(left, 0.0005))
        msg = JointState(name=names, position=[float(i)] + zeros[1:], velocity=zeros, effort=zeros)
        if clock_pub is not None:
            sim_ns = 1_000_000_000_000 + round(i * 1e9 / rate)
            msg.header.stamp = time_from_ns(sim_ns)
            clock_pub.publish(Clock(clock=msg.header.stamp))
        else:
            msg.header.stamp = node.get_clock().now().to_msg()
        pub.publish(msg)
    seconds = time.perf_counter() - start_t
    acked = pub.wait_for_all_acked(Duration(seconds=20))
    print(json.dumps({"published": n, "seconds": seconds, "all_acked": acked}), flush=True)
    node.destroy_node()
    rclpy.shutdown()


def _listen(expected: int) -> None:
    """Count /joint_states and /clock from a bag_player; call ~/resume; join the latched topic
    late. Prints one JSON line."""
    import rclpy
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from rosgraph_msgs.msg import Clock
    from escher_interfaces.msg import MotionState
    from sensor_msgs.msg import JointState
    from std_srvs.srv import Trigger

    rclpy.init()
    node = rclpy.create_node("bag_test_listener")
    indices: list[int] = []
    clocks: list[int] = []
    node.create_subscription(JointState, topics.JOINT_STATES,
                             lambda m: indices.append(int(m.position[0])),
                             QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE))
    node.create_subscription(Clock, topics.CLOCK,
                             lambda m: clocks.append(messages.time_nanoseconds(m.clock)),
                             QoSProfile(depth=10000, reliability=ReliabilityPolicy.BEST_EFFORT))

    def spin_until(cond, timeout):
        t0 = time.monotonic()
        while not cond() and time.monotonic() - t0 < timeout:
            rclpy.spin_once(node, timeout_sec=0.01)
        return cond()

    client = node.create_client(Trigger, topics.PLAYER_RESUME)
    assert client.wait_for_service(timeout_sec=30), f"no {topics.PLAYER_RESUME}"
    spin_until(lambda: node.count_publishers(topics.JOINT_STATES) > 0, 30)
    spin_until(lambda: False, 1.0)  # paused: nothing may arrive
    before_resume = len(indices)
    future = client.call_async(Trigger.Request())
    assert spin_until(future.done, 10) and future.result().success
    t_play = time.monotonic()
    spin_until(lambda: len(indices) >= expected, 60)
    play_wall = time.monotonic() - t_play
    spin_until(lambda: False, 0.5)  # anything extra would show up here
    late: list[str] = []
    node.create_subscription(MotionState, topics.MOTION_STATE, lambda m: late.append(m.behavior),
                             QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    spin_until(lambda: bool(late), 3.0)
    print(json.dumps({
        "before_resume": before_resume,
        "joint_state_count": len(indices),
        "first_index": indices[0] if indices else None,
        "order_ok": indices == list(range(indices[0], indices[0] + len(indices))) if indices else False,
        "play_wall_s": play_wall,
        "clock": {"count": len(clocks), "first": clocks[0] if clocks else None,
                  "last": clocks[-1] if clocks else None,
                  "monotonic": clocks == sorted(clocks)},
        "latched_late_joiner": late[0] if late else None,
    }), flush=True)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    if sys.argv[1] == "publish":
        _publish(int(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]) if len(sys.argv) > 4 else 10,
                 "--sim-clock" in sys.argv, "--default-transport" not in sys.argv)
    elif sys.argv[1] == "listen":
        _listen(int(sys.argv[2]))
    else:
        sys.exit(f"unknown role {sys.argv[1]!r}; accepted: publish, listen")

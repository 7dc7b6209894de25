"""A user-side node that talks to a running graph: behaviors, contacts, estimation, parameters."""
from __future__ import annotations

import time

import rclpy
from escher_interfaces.msg import FrictionEstimate, MotionState
from escher_interfaces.srv import EstimateFriction, SetBehavior, SetContact
from geometry_msgs.msg import WrenchStamped
from rcl_interfaces.srv import GetParameters
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState

from escher_core.model.postures import HAND_TO_BOX_PATH, POSTURES

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


class GraphError(RuntimeError):
    """The graph did not answer or refused a request (the message says which and why)."""


class GraphClient:
    def __init__(self, name: str = "escher_cli", domain_id: int | None = None):
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.motion_state: MotionState | None = None
        self.progress: list[FrictionEstimate] = []
        self.sim_time = 0.0
        self.node.create_subscription(MotionState, "/motion_manager/state", self._on_state, LATCHED)
        self.node.create_subscription(FrictionEstimate, "/friction_estimator/progress", self.progress.append, 100)
        self.node.create_subscription(Clock, "/clock", self._on_clock, 1)
        self.true_hand: list[tuple[float, float, float, float]] = []   # plots only: (t, fx, fy, fz)
        self.node.create_subscription(WrenchStamped, "/ground_truth/right_hand/wrench", self._on_truth, 100)
        self.posture_pub = self.node.create_publisher(JointState, "/momentum_controller/posture_target", 10)

    def _on_state(self, msg: MotionState) -> None:
        self.motion_state = msg

    def _on_truth(self, msg: WrenchStamped) -> None:
        f = msg.wrench.force
        self.true_hand.append((msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9, f.x, f.y, f.z))

    def _on_clock(self, msg: Clock) -> None:
        self.sim_time = msg.clock.sec + msg.clock.nanosec * 1e-9

    def spin_until(self, predicate, timeout: float) -> bool:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.02)
        return bool(predicate())

    def wait_sim(self, seconds: float, timeout: float = 300.0) -> None:
        """Let `seconds` of sim time pass."""
        self.spin_until(lambda: self.sim_time > 0, timeout)
        end = self.sim_time + seconds
        if not self.spin_until(lambda: self.sim_time >= end, timeout):
            raise GraphError(f"sim time did not advance {seconds} s within {timeout} s")

    def call(self, srv_type, name: str, request, timeout: float = 60.0, on_spin=None):
        client = self.node.create_client(srv_type, name)
        try:
            if not client.wait_for_service(timeout_sec=min(timeout, 60.0)):
                raise GraphError(f"service {name} is not available: is the graph running (escher launch)?")
            future = client.call_async(request)

            def done() -> bool:
                if on_spin is not None:
                    on_spin()
                return future.done()

            if not self.spin_until(done, timeout):
                raise GraphError(f"service {name} did not answer within {timeout} s")
            return future.result()
        finally:
            self.node.destroy_client(client)

    def set_behavior(self, behavior: str):
        return self.call(SetBehavior, "/motion_manager/set_behavior", SetBehavior.Request(behavior=behavior))

    def set_contact(self, hand: str, in_contact: bool, normal_force: float = 0.0):
        return self.call(SetContact, "/motion_manager/set_contact",
                         SetContact.Request(hand=hand, in_contact=in_contact, normal_force=normal_force))

    def wait_behavior(self, behavior: str, timeout: float = 120.0) -> bool:
        return self.spin_until(lambda: self.motion_state is not None and self.motion_state.behavior == behavior,
                               timeout)

    def estimate(self, request: EstimateFriction.Request, on_progress=None, timeout: float = 3600.0):
        seen = [len(self.progress)]

        def report() -> None:
            if on_progress is not None and len(self.progress) > seen[0]:
                on_progress(self.progress[-1])
                seen[0] = len(self.progress)

        return self.call(EstimateFriction, "/friction_estimator/estimate", request, timeout, on_spin=report)

    def get_parameter(self, node: str, name: str):
        res = self.call(GetParameters, f"/{node}/get_parameters", GetParameters.Request(names=[name]), 30.0)
        if not res.values:
            raise GraphError(f"{node} has no parameter {name}")
        value = res.values[0]
        return {1: value.bool_value, 2: value.integer_value, 3: value.double_value,
                4: value.string_value}.get(value.type)

    def request_behavior(self, behavior: str, attempts: int = 20) -> None:
        """set_behavior, retried while the motion manager waits for a stable stance (sim time passes)."""
        for _ in range(attempts):
            res = self.set_behavior(behavior)
            if res.success:
                return
            if not any(w in res.message for w in ("stable", "state estimate", "stood")):
                break
            self.wait_sim(0.5)
        raise GraphError(f"set_behavior {behavior}: {res.message}")

    def move_posture(self, start: dict, goal: dict, duration: float) -> None:
        """Joint teleop: a smooth (minimum-jerk) posture trajectory over `duration` s of sim time."""
        t0 = self.sim_time
        while True:
            s = min(1.0, (self.sim_time - t0) / duration)
            blend = 10 * s**3 - 15 * s**4 + 6 * s**5
            self.publish_posture({n: start[n] + blend * (goal[n] - start[n]) for n in goal})
            if s >= 1.0:
                return
            self.spin_until(lambda: False, 0.05)

    def hand_to_box(self, segment_time: float = 2.0) -> None:
        """The right palm onto the box top along the waypoints of escher_core.model.postures."""
        for start, goal in zip(HAND_TO_BOX_PATH, HAND_TO_BOX_PATH[1:]):
            self.move_posture(POSTURES[start], POSTURES[goal], segment_time)

    def publish_posture(self, target: dict[str, float]) -> None:
        msg = JointState(name=list(target), position=[float(v) for v in target.values()])
        self.posture_pub.publish(msg)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.context)

    def __enter__(self) -> "GraphClient":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

"""A user-side node that talks to a running graph: behaviors, contacts, estimation, parameters.

Names are escher_core.topics' (relative: a client in namespace /r1 talks to the graph in /r1).
"""
from __future__ import annotations

from escher_interfaces.msg import Footstep, FrictionEstimate, MotionState, WalkStatus
from escher_interfaces.srv import ApplyWrench, EstimateFriction, Footsteps, SetBehavior, SetContact, WalkTo
from geometry_msgs.msg import PolygonStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.srv import GetParameters
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from escher_core import messages, topics
from escher_core.model import names
from escher_core.model.postures import HAND_TO_BOX_PATH, POSTURES
from escher_core.motion.codes import RETRY_LATER
from escher_core.support.polygon import polygon_area
from escher_ros.session import Session, SessionError

LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


GraphError = SessionError   # the graph did not answer or refused a request (the message says which and why)


class GraphClient(Session):
    unavailable = ": is the graph running (escher launch)?"

    def __init__(self, name: str = "escher_cli", domain_id: int | None = None, namespace: str = ""):
        super().__init__(name, domain_id, namespace)
        self.motion_state: MotionState | None = None
        self.progress: list[FrictionEstimate] = []
        self.sim_time = 0.0
        self.node.create_subscription(MotionState, topics.MOTION_STATE, self._on_state, LATCHED)
        self.node.create_subscription(FrictionEstimate, topics.ESTIMATE_PROGRESS, self.progress.append, 100)
        self.node.create_subscription(Clock, topics.CLOCK, self._on_clock, 1)
        self.true_hand: list[tuple[float, float, float, float]] = []   # the right palm, plots only: (t, fx, fy, fz)
        self.node.create_subscription(WrenchStamped, topics.ground_truth_hand(names.hand("right"), "wrench"),
                                      self._on_truth, 100)
        self.posture_pub = self.node.create_publisher(JointState, topics.POSTURE_TARGET, 10)
        self.walk_status: WalkStatus | None = None
        self.node.create_subscription(WalkStatus, topics.WALK_STATUS, self._on_walk_status, LATCHED)
        self.support_regions: list[tuple[float, float]] = []   # (stamp s, area m^2) of each published region
        self.node.create_subscription(PolygonStamped, topics.SUPPORT_REGION, self._on_region, LATCHED)

    def _on_walk_status(self, msg: WalkStatus) -> None:
        self.walk_status = msg

    def _on_state(self, msg: MotionState) -> None:
        self.motion_state = msg

    def _on_truth(self, msg: WrenchStamped) -> None:
        f = msg.wrench.force
        self.true_hand.append((messages.stamp_seconds(msg), f.x, f.y, f.z))

    def _on_region(self, msg: PolygonStamped) -> None:
        area = polygon_area([(p.x, p.y) for p in msg.polygon.points])
        self.support_regions.append((messages.stamp_seconds(msg), area))

    def support_area(self) -> float | None:
        """m^2 of the last support region the motion manager published."""
        return self.support_regions[-1][1] if self.support_regions else None

    def robot_state(self, order: messages.JointOrder, timeout: float = 30.0):
        """(q, v) of one joint state and the odometry before it (what the nodes see), in
        Pinocchio's convention (escher_core.messages.robot_state)."""
        got: dict = {}
        subs = [self.node.create_subscription(Odometry, topics.ODOMETRY, lambda m: got.__setitem__("odom", m), 10),
                self.node.create_subscription(JointState, topics.JOINT_STATES,
                                              lambda m: got.__setitem__("joints", m) if "odom" in got else None, 10)]
        try:
            if not self.spin_until(lambda: "joints" in got, timeout):
                raise GraphError(f"no {topics.JOINT_STATES} and {topics.ODOMETRY} within {timeout} s")
            q, v, _ = messages.robot_state(got["odom"], got["joints"], order)
            return q, v
        finally:
            for sub in subs:
                self.node.destroy_subscription(sub)

    def _on_clock(self, msg: Clock) -> None:
        self.sim_time = messages.time_seconds(msg.clock)

    def wait_sim(self, seconds: float, timeout: float = 300.0) -> None:
        """Let `seconds` of sim time pass."""
        self.spin_until(lambda: self.sim_time > 0, timeout)
        end = self.sim_time + seconds
        if not self.spin_until(lambda: self.sim_time >= end, timeout):
            raise GraphError(f"sim time did not advance {seconds} s within {timeout} s")

    def set_behavior(self, behavior: str):
        return self.call(SetBehavior, topics.SET_BEHAVIOR, SetBehavior.Request(behavior=behavior))

    def set_contact(self, hand: str, in_contact: bool, normal_force: float = 0.0):
        """`hand`: a hand contact (left_hand, right_hand)."""
        return self.call(SetContact, topics.SET_CONTACT,
                         SetContact.Request(hand=hand, in_contact=in_contact, normal_force=normal_force))

    def walk_to(self, x: float, y: float, yaw: float, step_length: float = 0.0, step_duration: float = 0.0):
        """walk_to (m, rad, in the stance frame); the response (success, code, message, plan_id, steps, duration)."""
        return self.call(WalkTo, topics.WALK_TO, WalkTo.Request(x=float(x), y=float(y), yaw=float(yaw),
                                                                step_length=float(step_length),
                                                                step_duration=float(step_duration)))

    def footsteps(self, steps):
        """footsteps: (side, x, y, yaw) items in the stance frame (m, rad)."""
        req = Footsteps.Request(steps=[Footstep(side=s, x=float(x), y=float(y), yaw=float(a)) for s, x, y, a in steps])
        return self.call(Footsteps, topics.FOOTSTEPS, req)

    def wait_walk(self, plan_id: int, timeout: float = 600.0) -> WalkStatus:
        """Spin until the controller's walk `plan_id` is done or failed (or the robot fell); its last status."""
        def over() -> bool:
            s, m = self.walk_status, self.motion_state
            fell = m is not None and m.behavior == "fall"
            return fell or (s is not None and s.plan_id == plan_id and s.state in (WalkStatus.DONE, WalkStatus.FAILED))
        if not self.spin_until(over, timeout):
            raise GraphError(f"walk {plan_id} did not end within {timeout} s")
        return self.walk_status

    def push(self, link: str, force, duration: float):
        """comms_manager/apply_wrench: a world force (N) on `link` for `duration` s."""
        req = ApplyWrench.Request(link=link, duration=float(duration))
        req.wrench.force.x, req.wrench.force.y, req.wrench.force.z = (float(f) for f in force)
        res = self.call(ApplyWrench, topics.APPLY_WRENCH, req)
        if not res.success:
            raise GraphError(f"apply_wrench: {res.message}")
        return res

    def wait_behavior(self, behavior: str, timeout: float = 120.0) -> bool:
        return self.spin_until(lambda: self.motion_state is not None and self.motion_state.behavior == behavior,
                               timeout)

    def estimate(self, request: EstimateFriction.Request, on_progress=None, timeout: float = 3600.0):
        seen = [len(self.progress)]

        def report() -> None:
            if on_progress is not None and len(self.progress) > seen[0]:
                on_progress(self.progress[-1])
                seen[0] = len(self.progress)

        return self.call(EstimateFriction, topics.ESTIMATE, request, timeout, on_spin=report,
                         on_interrupt=self.cancel_estimate)

    def cancel_estimate(self):
        """Cancel the running estimation (its answer then says cancelled, code CANCELLED)."""
        return self.call(Trigger, topics.CANCEL_ESTIMATE, Trigger.Request(), 30.0)

    def get_parameter(self, node: str, name: str):
        res = self.call(GetParameters, topics.get_parameters(node), GetParameters.Request(names=[name]), 30.0)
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
            if res.code not in RETRY_LATER:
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

    def load_hand_on_box(self, normal_force: float, say=None, hand: str = names.hand("right")) -> None:
        """The box scene's approach (thesis 5.4): Stand -> Stand Manipulate, the palm onto the box
        top (`hand_to_box`), Multi-Contact with `hand` loaded to `normal_force` (N), settled.
        `say(text)`, if given, is told each stage; GraphError if the motion manager refuses one."""
        say = say or (lambda _text: None)
        for behavior in ("stand", "stand_manipulate"):
            self.request_behavior(behavior)
            say(f"behavior -> {behavior}")
            self.wait_sim(1.5)
        say("right palm to the box top (joint teleop)")
        self.hand_to_box()
        self.wait_sim(1.0)
        res = self.set_contact(hand, True, normal_force)
        if not res.success:
            raise GraphError(f"set_contact {hand}: {res.message}")
        if not self.wait_behavior("multi_contact", 60):
            raise GraphError("the motion manager did not enter multi_contact")
        say(f"multi-contact: loading {hand} to {normal_force} N")
        self.wait_sim(2.5)

    def publish_posture(self, target: dict[str, float]) -> None:
        msg = JointState(name=list(target), position=[float(v) for v in target.values()])
        self.posture_pub.publish(msg)

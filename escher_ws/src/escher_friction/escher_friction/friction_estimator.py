"""friction_estimator: the estimation service (thesis 5.4; eq. 5.3, 5.4, Algorithm 1).

Service /friction_estimator/estimate (escher_interfaces/EstimateFriction). A run needs the
motion manager in multi_contact with that hand in contact. It suspends the motion manager's
slip safeguard (the run slides on purpose), drives the hand wrench setpoint
/friction_estimator/hand_wrench by Algorithm 1 from the hand force it infers from the ankle
sensors and the CoG acceleration (escher_core.friction), publishes /friction_estimator/progress,
brings F_T back to 0, writes mu_s into the controller's `friction.<hand>_hand` parameter and
publishes the result latched on /friction_estimator/result.

It subscribes to sensor topics only, never to the simulator's truth topics (a test checks).
"""
from __future__ import annotations

import math
import sys
import threading
import time

import rclpy
from escher_interfaces.msg import FrictionEstimate, HandWrenchSetpoint, MotionState
from escher_interfaces.srv import EstimateFriction
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import Parameter as ParameterMsg
from rcl_interfaces.msg import ParameterType, ParameterValue
from rcl_interfaces.srv import GetParameters, SetParameters
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu, JointState
from std_srvs.srv import SetBool

from escher_core.friction.observer import ObserverConfig
from escher_core.friction.run import EstimationRequest, EstimationRun, RunOutput
from escher_core.friction.ticks import SENSOR_TOPICS, TickAssembler
from escher_core.model.robot_model import RobotModel

SENSOR_TYPES = {"/joint_states": JointState, "/pelvis/odom": Odometry, "/left_ankle_ft/wrench": WrenchStamped,
                "/right_ankle_ft/wrench": WrenchStamped, "/pelvis_imu/imu": Imu}
SENSOR_QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def fill_estimate(msg: FrictionEstimate, run: EstimationRun, out: RunOutput) -> FrictionEstimate:
    p, r = out.progress, run.request
    msg.hand, msg.f_t_desired, msg.f_n_desired = r.hand, p.f_t_desired, p.f_n_desired
    msg.f_t, msg.f_n, msg.mu, msg.mu_s = p.f_t, p.f_n, p.mu, p.mu_s
    msg.f_t_max, msg.f_n_at_max, msg.t_max, msg.elapsed = p.f_t_max, p.f_n_at_max, p.t_max, p.elapsed
    msg.slip_detected, msg.phase = p.slip_detected, p.phase
    msg.start_time, msg.step, msg.step_period = run.t0, r.step, r.step_period
    msg.hold_time, msg.max_tangential_force, msg.direction = r.hold_time, r.max_tangential_force, r.direction
    return msg


class FrictionEstimator(Node):
    def __init__(self) -> None:
        super().__init__("friction_estimator")
        self.set_parameters([Parameter("use_sim_time", value=True)])
        self.declare_parameter("default_step_period", 1.0)        # s
        self.declare_parameter("default_hold_time", 3.5)          # s (thesis 5.4.3)
        self.declare_parameter("default_max_tangential_force", 30.0)  # N
        self.declare_parameter("timeout", 120.0)                  # s of sim time per run
        self.declare_parameter("ramp_down_time", 1.0)             # s
        self.declare_parameter("force_cutoff_hz", 5.0)            # low-pass of the ankle forces
        self.declare_parameter("dt", 0.001)                       # s, the sensor tick
        self.declare_parameter("progress_rate", 50.0)             # Hz of sim time
        self.declare_parameter("controller_node", "momentum_controller")
        # the hand's friction in the controller while probing: the controller must be allowed to
        # push past the surface's cone to find it (thesis 5.4); the estimate replaces it afterwards
        self.declare_parameter("probe_friction", 2.0)
        self.declare_parameter("sensor_timeout", 10.0)           # s of wall time without a sensor tick
        self.model = RobotModel()
        self.assembler = TickAssembler(self.model.joint_names)
        self.lock = threading.Lock()
        self.run: EstimationRun | None = None
        self.finished = threading.Event()
        self.last_output: RunOutput | None = None
        self.abort_reason = ""
        self.motion_state: MotionState | None = None
        self.ticks_in_run = 0

        sensors = MutuallyExclusiveCallbackGroup()
        for topic, msg_type in SENSOR_TYPES.items():
            self.create_subscription(msg_type, topic, lambda msg, t=topic: self.on_sensor(t, msg), SENSOR_QOS,
                                     callback_group=sensors)
        self.create_subscription(MotionState, "/motion_manager/state", self.on_motion_state, LATCHED,
                                 callback_group=sensors)
        self.pub_setpoint = self.create_publisher(HandWrenchSetpoint, "~/hand_wrench", 10)
        self.pub_progress = self.create_publisher(FrictionEstimate, "~/progress", 100)
        self.pub_result = self.create_publisher(FrictionEstimate, "~/result", LATCHED)
        clients = ReentrantCallbackGroup()
        self.safeguard = self.create_client(SetBool, "/motion_manager/suspend_slip_safeguard", callback_group=clients)
        controller = self.get_parameter("controller_node").value
        self.controller_params = self.create_client(SetParameters, f"/{controller}/set_parameters",
                                                    callback_group=clients)
        self.controller_get = self.create_client(GetParameters, f"/{controller}/get_parameters",
                                                 callback_group=clients)
        self.create_service(EstimateFriction, "~/estimate", self.on_estimate, callback_group=ReentrantCallbackGroup())

    # --- inputs ----------------------------------------------------------------------------
    def on_motion_state(self, msg: MotionState) -> None:
        self.motion_state = msg
        with self.lock:
            if self.run is not None and not self.finished.is_set() and not self.hand_in_contact(self.run.request.hand):
                self.abort_reason = f"contact lost: motion manager in '{msg.behavior}' ({msg.message})"

    def hand_in_contact(self, hand: str) -> bool:
        s = self.motion_state
        return (s is not None and s.behavior == "multi_contact"
                and any(c in (hand, f"{hand}_hand") for c in s.contacts))

    def on_sensor(self, topic: str, msg) -> None:
        ticks = self.assembler.add(topic, msg)
        with self.lock:
            if self.run is None or self.finished.is_set():
                return
            for tick in ticks:
                if self.run.t0 < 0:
                    self.run = self.start_run(self.run.request, tick.t)
                out = self.run.step(tick)
                self.last_tick_wall = time.monotonic()
                self.last_output = out
                self.ticks_in_run += 1
                if self.abort_reason:
                    self.finish(out, aborted=True)
                    return
                self.publish_setpoint(out)
                if self.ticks_in_run % self.progress_every == 0 or out.done:
                    self.pub_progress.publish(fill_estimate(self.stamped(FrictionEstimate(), tick.stamp_ns), self.run, out))
                if out.done:
                    self.finish(out, aborted=not (out.result and out.result.slip_detected))
                    return

    # --- the run ---------------------------------------------------------------------------
    def start_run(self, request: EstimationRequest, t0: float) -> EstimationRun:
        config = ObserverConfig(dt=float(self.get_parameter("dt").value),
                                force_cutoff_hz=float(self.get_parameter("force_cutoff_hz").value))
        return EstimationRun(self.model, request, t0, config)

    def stamped(self, msg, stamp_ns: int):
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
        return msg

    def publish_setpoint(self, out: RunOutput, weight: float = 1.0) -> None:
        sp = HandWrenchSetpoint(hand=self.run.request.hand, weight=weight)
        sp.header.stamp = self.get_clock().now().to_msg()
        sp.wrench.force.x, sp.wrench.force.y, sp.wrench.force.z = (float(v) for v in out.setpoint)
        self.pub_setpoint.publish(sp)

    def finish(self, out: RunOutput, aborted: bool) -> None:
        if aborted:  # release F_T at once; the motion manager's own setpoint takes over again
            self.publish_setpoint(out, weight=0.0)
        self.last_output = out
        self.finished.set()

    def on_estimate(self, request, response):
        defaults = EstimationRequest(
            step_period=float(self.get_parameter("default_step_period").value),
            hold_time=float(self.get_parameter("default_hold_time").value),
            max_tangential_force=float(self.get_parameter("default_max_tangential_force").value),
            timeout=float(self.get_parameter("timeout").value),
            ramp_down_time=float(self.get_parameter("ramp_down_time").value))
        req = EstimationRequest.from_service(request, defaults)
        problem = req.validate()
        if not problem and not self.hand_in_contact(req.hand):
            state = self.motion_state.behavior if self.motion_state else "unknown (no /motion_manager/state yet)"
            problem = (f"the {req.hand} hand is not in contact: estimation needs the motion manager in "
                       f"multi_contact with that hand in contact, it is in '{state}'")
        with self.lock:
            if not problem and self.run is not None and not self.finished.is_set():
                problem = "an estimation is already running; wait for its result"
            if problem:
                response.success, response.message = False, problem
                self.get_logger().warn(f"estimate rejected: {problem}")
                return response
            self.progress_every = max(1, int(round(1.0 / (float(self.get_parameter("dt").value)
                                                           * float(self.get_parameter("progress_rate").value)))))
            self.abort_reason, self.ticks_in_run, self.last_output = "", 0, None
            self.finished.clear()
            self.run = _PendingRun(req)   # the first complete sensor tick starts it (t0)
        self.get_logger().info(f"estimating friction at the {req.hand} hand: F_N,d {req.normal_force} N, "
                               f"k {req.step} N per {req.step_period} s")
        self.call_quietly(self.safeguard, SetBool.Request(data=True))
        previous_mu = self.get_controller_friction(req.hand)
        self.set_controller_friction(req.hand, float(self.get_parameter("probe_friction").value))
        silence = float(self.get_parameter("sensor_timeout").value)
        self.last_tick_wall = time.monotonic()
        while not self.finished.wait(0.1):
            if time.monotonic() - self.last_tick_wall > silence or not rclpy.ok():
                with self.lock:
                    self.abort_reason = self.abort_reason or (
                        f"no sensor data for {silence:.0f} s: the simulation (or replay) stopped")
                    self.finished.set()
        self.call_quietly(self.safeguard, SetBool.Request(data=False))
        return self.respond(response, previous_mu)

    def respond(self, response, previous_mu: float | None):
        out, run = self.last_output, self.run
        result = out.result if out is not None else None
        ok = (not self.abort_reason and result is not None and result.slip_detected
              and math.isfinite(result.mu_s))
        msg = FrictionEstimate(state=FrictionEstimate.SUCCEEDED if ok else FrictionEstimate.ABORTED)
        if out is not None and isinstance(run, EstimationRun):
            fill_estimate(msg, run, out)
            msg.header.stamp = self.get_clock().now().to_msg()
        if ok:
            response.success, response.mu_s = True, float(result.mu_s)
            response.f_t_max, response.f_n_at_max = float(result.f_t_max), float(result.f_n_at_max)
            response.duration = float(result.duration)
            widened = self.set_controller_friction(run.request.hand, result.mu_s)
            response.message = (f"mu_s = {result.mu_s:.4f} (F_T,max {result.f_t_max:.3f} N at F_N "
                                f"{result.f_n_at_max:.3f} N); {widened}")
        else:
            why = self.abort_reason or (f"Algorithm 1 ended without slip ({result.reason})" if result else "no result")
            restored = (self.set_controller_friction(run.request.hand, previous_mu) if previous_mu is not None
                        else "the controller's previous friction is unknown")
            response.success, response.message = False, f"aborted: {why}; {restored} (unchanged)"
            response.mu_s = float(result.mu_s) if result is not None else math.nan
            response.duration = float(result.duration) if result is not None else 0.0
        msg.message, msg.mu_s = response.message, response.mu_s
        msg.phase = "done" if ok else "aborted"
        self.pub_result.publish(msg)
        self.get_logger().info(f"estimate: {response.message}")
        return response

    def get_controller_friction(self, hand: str) -> float | None:
        """The controller's friction.<hand>_hand now, or None when it does not answer."""
        name = f"friction.{hand}_hand"
        result = self.call_quietly(self.controller_get, GetParameters.Request(names=[name]), wait=5.0)
        if result is None or not result.values or result.values[0].type != ParameterType.PARAMETER_DOUBLE:
            return None
        return float(result.values[0].double_value)

    def set_controller_friction(self, hand: str, mu: float) -> str:
        name = f"friction.{hand}_hand"
        req = SetParameters.Request(parameters=[ParameterMsg(
            name=name, value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(mu)))])
        result = self.call_quietly(self.controller_params, req, wait=5.0)
        if result is None:
            return f"could not set the controller's {name} (no answer)"
        if not result.results[0].successful:
            return f"the controller refused {name}: {result.results[0].reason}"
        return f"controller {name} set to {mu:.4f}"

    def call_quietly(self, client, request, wait: float = 2.0):
        """Call a service if it is there; returns the response or None (never blocks long)."""
        if not client.wait_for_service(timeout_sec=wait):
            self.get_logger().warn(f"service {client.srv_name} not available")
            return None
        done = threading.Event()
        future = client.call_async(request)
        future.add_done_callback(lambda _: done.set())
        if not done.wait(wait):
            return None
        return future.result()


class _PendingRun:
    """A request accepted but not started: t0 < 0 until the first sensor tick."""

    t0 = -1.0

    def __init__(self, request: EstimationRequest):
        self.request = request


def main(argv: list[str] | None = None) -> int:
    rclpy.init(args=argv if argv is not None else sys.argv)
    node = FrictionEstimator()
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    try:
        executor.spin()
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())

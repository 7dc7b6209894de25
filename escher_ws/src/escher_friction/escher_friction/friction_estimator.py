"""friction_estimator: the estimation service (thesis 5.4; eq. 5.3, 5.4, Algorithm 1).

Service ~/estimate (escher_interfaces/EstimateFriction); ~/cancel (std_srvs/Trigger) ends the
running estimation: F_T,d ramps back to 0 and the answer says cancelled (code CANCELLED). A run needs the motion manager in
multi_contact with that hand in contact. It suspends the motion manager's slip safeguard (the run
slides on purpose), drives the hand wrench setpoint ~/hand_wrench by Algorithm 1 from the hand
force it infers from the ankle sensors and the CoG acceleration (escher_core.friction), publishes
~/progress, brings F_T back to 0, writes mu_s into the controller's `friction.<hand>` parameter
and publishes the result latched on ~/result. The request's life (pending, scheduled start,
running, done, aborted with a code) is escher_core.friction.lifecycle; this node keeps threads,
services and messages. Names: escher_core.topics; parameters: config/friction_estimator.yaml.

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
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu, JointState
from std_srvs.srv import SetBool, Trigger

from escher_core import messages, topics
from escher_core.friction.config import EstimatorConfig
from escher_core.friction.lifecycle import ContactState, EstimationLifecycle, RunCode
from escher_core.friction.run import RunOutput, conservative_mu, uncertainty
from escher_core.friction.surfaces import SurfaceMemory
from escher_core.friction.ticks import TickAssembler
from escher_core.model.robot_model import RobotModel
from escher_friction.estimate_message import fill_estimate
from escher_ros.conversions import fill_vector, stamped
from escher_ros.intake import CallbackFirstLock, IntakeThread, TakenByCaller, taken_by_intake
from escher_ros.node_main import run_node
from escher_ros.parameters import NodeParameters

NODE = topics.FRICTION_ESTIMATOR
SENSOR_TYPES = {topics.JOINT_STATES: JointState, topics.ODOMETRY: Odometry, topics.LEFT_ANKLE_FT: WrenchStamped,
                topics.RIGHT_ANKLE_FT: WrenchStamped, topics.IMU: Imu}
SENSOR_QOS = QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


class FrictionEstimator(Node):
    def __init__(self) -> None:
        super().__init__(NODE)
        self.params = NodeParameters(self)
        config = EstimatorConfig.from_parameters(self.params.values)   # ValueError: a bad imu_weight
        self.model = RobotModel()
        self.assembler = TickAssembler(self.model.joint_names, horizon_ns=int(config.tick_horizon * 1e9),
                                       namespace=self.get_namespace())
        self.lock = CallbackFirstLock()   # the intake thread takes it with lock.intake()
        self.lifecycle = EstimationLifecycle(self.model)
        self.finished = threading.Event()
        self.started = threading.Event()     # the run has its start tick (t0)
        self.run_stamp_ns = 0               # stamp of the run's newest tick (its setpoints carry it)
        self.dropped_at_start = 0
        self.progress_every = 1
        self.last_tick_wall = time.monotonic()
        self.latest_tick_time = math.nan   # s, sim time of the newest complete sensor tick

        # the sensor topics are taken on their own thread, not by the executor (escher_ros.intake):
        # at 1 kHz the executor's per-callback cost lost messages; every tick counts here
        # (and the motion state with them, so that a state and the sensors of the same instant are
        # seen in the order they were sent)
        direct = TakenByCaller()
        subs = [self.create_subscription(msg_type, topic, taken_by_intake, SENSOR_QOS, callback_group=direct)
                for topic, msg_type in SENSOR_TYPES.items()]
        state_sub = self.create_subscription(MotionState, topics.MOTION_STATE, taken_by_intake, LATCHED,
                                             callback_group=direct)
        self.state_topic = state_sub.topic_name
        # while no request is served the sensors are taken serialized: only their stamps are read
        self.intake = IntakeThread(self, subs + [state_sub], self.on_message, self.on_intake_error,
                                   name="sensor intake",
                                   raw=lambda topic: topic != self.state_topic and not self.lifecycle.busy)
        self.newest_raw_ns = -1    # newest stamp taken serialized: ticks up to it are incomplete
        self.pub_setpoint = self.create_publisher(HandWrenchSetpoint, topics.private(NODE, topics.ESTIMATOR_HAND_WRENCH), 10)
        self.pub_progress = self.create_publisher(FrictionEstimate, topics.private(NODE, topics.ESTIMATE_PROGRESS), 100)
        self.pub_result = self.create_publisher(FrictionEstimate, topics.private(NODE, topics.ESTIMATE_RESULT), LATCHED)
        clients = ReentrantCallbackGroup()
        self.safeguard = self.create_client(SetBool, topics.SUSPEND_SLIP_SAFEGUARD, callback_group=clients)
        self.controller_params = self.create_client(SetParameters, topics.set_parameters(config.controller_node),
                                                    callback_group=clients)
        self.controller_get = self.create_client(GetParameters, topics.get_parameters(config.controller_node),
                                                 callback_group=clients)
        self.create_service(EstimateFriction, topics.private(NODE, topics.ESTIMATE), self.on_estimate,
                            callback_group=ReentrantCallbackGroup())
        self.create_service(Trigger, topics.private(NODE, topics.CANCEL_ESTIMATE), self.on_cancel,
                            callback_group=ReentrantCallbackGroup())
        self.intake.start()

    def destroy_node(self) -> None:
        self.intake.stop()
        super().destroy_node()

    # --- inputs (on the intake thread) ------------------------------------------------------
    def on_message(self, topic: str, msg) -> None:
        if topic == self.state_topic:
            with self.lock.intake():
                self.lifecycle.on_contact_state(ContactState(msg.behavior, tuple(msg.contacts), msg.message))
        else:
            self.on_sensor(topic, msg)

    def on_intake_error(self, err: BaseException) -> None:
        with self.lock:
            if self.lifecycle.abort(RunCode.INTAKE_FAILED, f"sensor intake failed: {type(err).__name__}: {err}"):
                self.finished.set()

    def on_sensor(self, topic: str, msg) -> None:
        if isinstance(msg, bytes):   # idle: keep the newest stamp only
            stamp = messages.cdr_header_stamp_nanoseconds(msg)
            self.newest_raw_ns = max(self.newest_raw_ns, stamp)
            self.latest_tick_time = self.newest_raw_ns * 1e-9
            return
        if self.newest_raw_ns >= 0:  # the first deserialized message since idling
            self.assembler.skip_through(self.newest_raw_ns)
            self.newest_raw_ns = -1
        ticks = self.assembler.add(topic, msg)
        with self.lock.intake():
            self.latest_tick_time = ticks[-1].t if ticks else self.latest_tick_time
            if not self.lifecycle.active:
                return
            for tick in ticks:
                self.last_tick_wall = time.monotonic()
                step = self.lifecycle.on_tick(tick)
                if step is None:
                    if not self.lifecycle.active:      # aborted at its start tick
                        self.finished.set()
                        return
                    continue
                if step.started:
                    self.dropped_at_start = self.assembler.dropped
                    self.started.set()
                self.run_stamp_ns = tick.stamp_ns
                if step.send_setpoint:
                    self.publish_setpoint(step.output)
                    if self.lifecycle.ticks % self.progress_every == 0 or step.output.done:
                        self.pub_progress.publish(fill_estimate(stamped(FrictionEstimate(), tick.stamp_ns),
                                                                self.lifecycle.run, step.output, *self.tick_counts()))
                if step.ended:
                    if step.aborted:  # release F_T at once; the motion manager's own setpoint takes over again
                        self.publish_setpoint(step.output, weight=0.0)
                    self.finished.set()
                    return

    def tick_counts(self) -> tuple[int, int]:
        """(sensor ticks used, ticks dropped incomplete) since the run started."""
        return self.lifecycle.ticks, self.assembler.dropped - self.dropped_at_start

    # --- the run ---------------------------------------------------------------------------
    def publish_setpoint(self, out: RunOutput, weight: float = 1.0) -> None:
        """The hand wrench setpoint of `out`, stamped with the tick it answers."""
        sp = stamped(HandWrenchSetpoint(hand=self.lifecycle.request.hand, weight=weight), self.run_stamp_ns)
        fill_vector(sp.wrench.force, out.setpoint)
        self.pub_setpoint.publish(sp)

    def on_estimate(self, request, response):
        config = EstimatorConfig.from_parameters(self.params.values)
        req = config.request_from_service(request)
        stored = None
        if req.surface_id and req.method == "fast" and not req.validate():
            try:
                stored = SurfaceMemory(config.surface_memory).get(req.surface_id)
            except (ValueError, OSError) as err:   # an unreadable file: a full estimate
                self.get_logger().warn(f"surface memory not read: {err}")
        with self.lock:
            accepted = self.lifecycle.accept(req, config.observer(), self.latest_tick_time, stored)
            if not accepted.ok:
                response.success, response.code, response.message = False, int(accepted.code), accepted.message
                self.get_logger().warn(f"estimate rejected: {accepted.message}")
                return response
            self.progress_every = max(1, int(round(1.0 / (config.dt * config.progress_rate))))
            self.dropped_at_start = self.assembler.dropped
            self.finished.clear()
            self.started.clear()
            self.last_tick_wall = time.monotonic()
        how = (f"fast: ramp {req.ramp_rate} N/s" if req.method == "fast"
               else f"k {req.step} N per {req.step_period} s")
        self.get_logger().info(f"estimating friction at {req.hand}: F_N,d {req.normal_force} N, {how}"
                               + (f", from t = {req.start_time:.3f} s" if req.start_time > 0 else ""))
        try:
            previous_mu = None
            if self.wait_while_running(self.started, config.sensor_timeout):   # calibrating: F_T,d is still 0
                self.call_quietly(self.safeguard, SetBool.Request(data=True))
                previous_mu = self.get_controller_friction(req.hand)
                self.set_controller_friction(req.hand, config.probe_friction)
                self.wait_while_running(self.finished, config.sensor_timeout)
                self.call_quietly(self.safeguard, SetBool.Request(data=False))
            return self.respond(response, previous_mu)
        finally:
            with self.lock:
                self.lifecycle.release()

    def on_cancel(self, request, response):
        with self.lock:
            response.success = self.lifecycle.cancel("on request (~/cancel), F_T,d ramped back to 0")
            if response.success and not self.lifecycle.active:   # it was waiting for its start tick
                self.finished.set()
        response.message = "cancelling the estimation" if response.success else "no estimation is running"
        return response

    def wait_while_running(self, event: threading.Event, silence: float) -> bool:
        """Wait for `event` (the start or the end of the run); False if the run finished first.
        Aborts the run when no sensor tick has come for `silence` s of wall time."""
        while not event.wait(0.1):
            if self.finished.is_set():
                return False
            if time.monotonic() - self.last_tick_wall > silence or not rclpy.ok():
                with self.lock:
                    self.lifecycle.abort(RunCode.NO_SENSOR_DATA,
                                         f"no sensor data for {silence:.0f} s: the simulation (or replay) stopped")
                    self.finished.set()
                return False
        return True

    def respond(self, response, previous_mu: float | None):
        out, run = self.lifecycle.last_output, self.lifecycle.run
        outcome = self.lifecycle.outcome()
        result = out.result if out is not None else None
        msg = FrictionEstimate(state=FrictionEstimate.SUCCEEDED if outcome.ok else FrictionEstimate.ABORTED,
                               code=int(outcome.code))
        if out is not None and run is not None:
            fill_estimate(stamped(msg, self.run_stamp_ns), run, out, *self.tick_counts())
        hand, request = self.lifecycle.request.hand, self.lifecycle.request
        response.method = request.method
        response.mu_s_sigma, response.mu_k_estimate, response.mu_k_sigma = uncertainty(result)
        response.mu_s_applied = math.nan
        if outcome.ok:
            response.success, response.mu_s = True, float(result.mu_s)
            response.f_t_max, response.f_n_at_max = float(result.f_t_max), float(result.f_n_at_max)
            response.duration = float(result.duration)
            response.mu_s_applied = conservative_mu(result, request.conservative_sigmas)
            response.message = (f"{outcome.message}; {self.set_controller_friction(hand, response.mu_s_applied)}"
                                f"{self.remember(request, result)}")
        else:
            if not self.started.is_set():
                restored = "the controller's friction was not touched"
            elif previous_mu is not None:
                restored = self.set_controller_friction(hand, previous_mu) + " (unchanged)"
            else:
                restored = "the controller's previous friction is unknown (unchanged)"
            ended = "cancelled" if outcome.code == RunCode.CANCELLED else "aborted"
            response.success, response.message = False, f"{ended}: {outcome.message}; {restored}"
            response.mu_s = float(result.mu_s) if result is not None else math.nan
            response.duration = float(result.duration) if result is not None else 0.0
        response.code = int(outcome.code)
        msg.message, msg.mu_s = response.message, response.mu_s
        msg.phase = "done" if outcome.ok else ended
        self.pub_result.publish(msg)
        used, dropped = self.tick_counts()
        self.get_logger().info(f"estimate: {response.message} ({used} sensor ticks, {dropped} dropped incomplete)")
        if dropped:
            self.get_logger().warn(f"{dropped} sensor ticks were incomplete (a message missing) and were "
                                   "skipped: the estimate may differ from an offline re-run of a recording")
        return response

    def remember(self, request, result) -> str:
        """Store a fast estimate of a named surface in the surface memory (escher_core.friction.
        surfaces): '' or what was stored, for the response's message."""
        if not request.surface_id or request.method != "fast":
            return ""
        memory = SurfaceMemory(EstimatorConfig.from_parameters(self.params.values).surface_memory)
        try:
            if result.confirmed:
                s = memory.confirm(request.surface_id, self.latest_tick_time)
                return f"; surface {s.id!r} confirmed ({s.confirmations} confirmation(s), {memory.path})"
            s = memory.store(request.surface_id, result.mu_s, result.mu_s_sigma, result.mu_k, result.mu_k_sigma,
                             self.latest_tick_time)
        except (ValueError, OSError) as err:      # a result without sigma, an unwritable file
            return f"; surface {request.surface_id!r} not stored: {err}"
        return (f"; surface {s.id!r} stored in {memory.path}: mu_s {s.mu_s:.4f} +- {s.mu_s_sigma:.4f} "
                f"over {s.estimates} estimate(s)")

    def get_controller_friction(self, hand: str) -> float | None:
        """The controller's friction.<hand> now, or None when it does not answer."""
        name = f"friction.{hand}"
        result = self.call_quietly(self.controller_get, GetParameters.Request(names=[name]), wait=5.0)
        if result is None or not result.values or result.values[0].type != ParameterType.PARAMETER_DOUBLE:
            return None
        return float(result.values[0].double_value)

    def set_controller_friction(self, hand: str, mu: float) -> str:
        name = f"friction.{hand}"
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


def main(argv: list[str] | None = None) -> int:
    # threads: the service waits for the run while the executor serves the clients it calls
    return run_node(NODE, FrictionEstimator, argv, executor=lambda: MultiThreadedExecutor(num_threads=4))


if __name__ == "__main__":
    sys.exit(main())

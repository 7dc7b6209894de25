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
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu, JointState
from std_srvs.srv import SetBool

from escher_core import messages
from escher_core.friction.cog_acceleration import MEASURED_IMU_WEIGHT, imu_weight_from_setting
from escher_core.friction.observer import ObserverConfig
from escher_core.friction.run import EstimationRequest, EstimationRun, RunOutput
from escher_core.friction.ticks import TickAssembler
from escher_core.model.robot_model import RobotModel
from escher_ros.intake import IntakeThread, TakenByCaller, taken_by_intake
from escher_ros.node_main import run_node

SENSOR_TYPES = {"/joint_states": JointState, "/pelvis/odom": Odometry, "/left_ankle_ft/wrench": WrenchStamped,
                "/right_ankle_ft/wrench": WrenchStamped, "/pelvis_imu/imu": Imu}
SENSOR_QOS = QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE)
STATE_TOPIC = "/motion_manager/state"
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def fill_estimate(msg: FrictionEstimate, run: EstimationRun, out: RunOutput, ticks: int = 0,
                  dropped: int = 0) -> FrictionEstimate:
    p, r = out.progress, run.request
    msg.hand, msg.f_t_desired, msg.f_n_desired = r.hand, p.f_t_desired, p.f_n_desired
    msg.f_t, msg.f_n, msg.mu, msg.mu_s = p.f_t, p.f_n, p.mu, p.mu_s
    msg.f_t_max, msg.f_n_at_max, msg.t_max, msg.elapsed = p.f_t_max, p.f_n_at_max, p.t_max, p.elapsed
    msg.slip_detected, msg.phase = p.slip_detected, p.phase
    msg.start_time, msg.step, msg.step_period = run.t0, r.step, r.step_period
    msg.hold_time, msg.max_tangential_force, msg.direction = r.hold_time, r.max_tangential_force, r.direction
    msg.fine_step = r.fine_step
    msg.ticks, msg.dropped_ticks = ticks, dropped
    setting = run.observer.cog.fixed_weight
    msg.imu_weight_setting = MEASURED_IMU_WEIGHT if setting is None else float(setting)
    msg.imu_weight = [float(w) for w in run.observer.cog.imu_weight]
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
        # the IMU's weight in the CoG-acceleration fusion: -1 = measured in the calibration second
        # (minimum variance); 0.5 = the thesis's equal fusion; any value in [0, 1] fixes it
        self.declare_parameter("imu_weight", MEASURED_IMU_WEIGHT)
        self.declare_parameter("progress_rate", 50.0)             # Hz of sim time
        self.declare_parameter("controller_node", "momentum_controller")
        # the hand's friction in the controller while probing: the controller must be allowed to
        # push past the surface's cone to find it (thesis 5.4); the estimate replaces it afterwards
        self.declare_parameter("probe_friction", 2.0)
        self.declare_parameter("sensor_timeout", 10.0)           # s of wall time without a sensor tick
        # s of sim time an incomplete tick waits for its missing messages before it is given up:
        # a sample DDS lost is resent by reliable repair, which can take a writer heartbeat period
        self.declare_parameter("tick_horizon", 2.0)
        horizon = float(self.get_parameter("tick_horizon").value)
        if not horizon > 0:
            raise ValueError(f"tick_horizon must be > 0 s, got {horizon}")
        self.imu_weight = imu_weight_from_setting(float(self.get_parameter("imu_weight").value))
        self.model = RobotModel()
        self.assembler = TickAssembler(self.model.joint_names, horizon_ns=int(horizon * 1e9))
        self.lock = threading.Lock()
        self.run: EstimationRun | None = None
        self.finished = threading.Event()
        self.started = threading.Event()     # the run has its start tick (t0)
        self.busy = False                    # a request is being served (from acceptance to response)
        self.last_output: RunOutput | None = None
        self.abort_reason = ""
        self.motion_state: MotionState | None = None
        self.ticks_in_run = 0
        self.run_stamp_ns = 0               # stamp of the run's newest tick (its setpoints carry it)
        self.dropped_at_start = 0
        self.latest_tick_time = math.nan   # s, sim time of the newest complete sensor tick

        # the sensor topics are taken on their own thread, not by the executor (escher_ros.intake):
        # at 1 kHz the executor's per-callback cost lost messages; every tick counts here
        # (and the motion state with them, so that a state and the sensors of the same instant are
        # seen in the order they were sent)
        direct = TakenByCaller()
        subs = [self.create_subscription(msg_type, topic, taken_by_intake, SENSOR_QOS, callback_group=direct)
                for topic, msg_type in SENSOR_TYPES.items()]
        subs.append(self.create_subscription(MotionState, STATE_TOPIC, taken_by_intake, LATCHED,
                                             callback_group=direct))
        # while no request is served the sensors are taken serialized: only their stamps are read
        self.intake = IntakeThread(self, subs, self.on_message, self.on_intake_error, name="sensor intake",
                                   raw=lambda topic: topic != STATE_TOPIC and not self.busy)
        self.newest_raw_ns = -1    # newest stamp taken serialized: ticks up to it are incomplete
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
        self.intake.start()

    def destroy_node(self) -> None:
        self.intake.stop()
        super().destroy_node()

    # --- inputs (on the intake thread) ------------------------------------------------------
    def on_message(self, topic: str, msg) -> None:
        if topic == STATE_TOPIC:
            self.on_motion_state(msg)
        else:
            self.on_sensor(topic, msg)

    def on_motion_state(self, msg: MotionState) -> None:
        with self.lock:
            self.motion_state = msg
            if self.running() and self.run.t0 >= 0 and not self.hand_in_contact(self.run.request.hand):
                self.abort_reason = f"contact lost: motion manager in '{msg.behavior}' ({msg.message})"

    def running(self) -> bool:
        """A request is accepted and not finished (it may wait for its start tick)."""
        return self.run is not None and not self.finished.is_set()

    def hand_in_contact(self, hand: str) -> bool:
        s = self.motion_state
        return (s is not None and s.behavior == "multi_contact"
                and any(c in (hand, f"{hand}_hand") for c in s.contacts))

    def contact_problem(self, hand: str) -> str:
        state = self.motion_state.behavior if self.motion_state else "unknown (no /motion_manager/state yet)"
        return (f"the {hand} hand is not in contact: estimation needs the motion manager in "
                f"multi_contact with that hand in contact, it is in '{state}'")

    def on_intake_error(self, err: BaseException) -> None:
        with self.lock:
            self.abort_reason = self.abort_reason or f"sensor intake failed: {type(err).__name__}: {err}"
            if self.running():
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
        with self.lock:
            self.latest_tick_time = ticks[-1].t if ticks else self.latest_tick_time
            if not self.running():
                return
            for tick in ticks:
                self.last_tick_wall = time.monotonic()
                if self.run.t0 < 0:
                    if tick.t < self.run.request.start_time - 1e-10:
                        continue          # a requested start time not reached yet
                    if not self.hand_in_contact(self.run.request.hand):
                        self.abort_reason = f"at the start tick (t = {tick.t:.3f} s): {self.contact_problem(self.run.request.hand)}"
                        self.finished.set()
                        return
                    self.run = self.start_run(self.run.request, tick.t)
                    self.dropped_at_start = self.assembler.dropped
                    self.started.set()
                out = self.run.step(tick)
                self.last_output, self.run_stamp_ns = out, tick.stamp_ns
                self.ticks_in_run += 1
                if self.abort_reason:
                    self.finish(out, aborted=True)
                    return
                self.publish_setpoint(out)
                if self.ticks_in_run % self.progress_every == 0 or out.done:
                    self.pub_progress.publish(fill_estimate(self.stamped(FrictionEstimate(), tick.stamp_ns),
                                                            self.run, out, *self.tick_counts()))
                if out.done:
                    self.finish(out, aborted=not (out.result and out.result.slip_detected))
                    return

    def tick_counts(self) -> tuple[int, int]:
        """(sensor ticks used, ticks dropped incomplete) since the run started."""
        return self.ticks_in_run, self.assembler.dropped - self.dropped_at_start

    # --- the run ---------------------------------------------------------------------------
    def start_run(self, request: EstimationRequest, t0: float) -> EstimationRun:
        config = ObserverConfig(dt=float(self.get_parameter("dt").value),
                                force_cutoff_hz=float(self.get_parameter("force_cutoff_hz").value),
                                imu_weight=self.imu_weight)
        return EstimationRun(self.model, request, t0, config)

    def stamped(self, msg, stamp_ns: int):
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
        return msg

    def publish_setpoint(self, out: RunOutput, weight: float = 1.0) -> None:
        """The hand wrench setpoint of `out`, stamped with the tick it answers."""
        sp = self.stamped(HandWrenchSetpoint(hand=self.run.request.hand, weight=weight), self.run_stamp_ns)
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
        with self.lock:
            # a run scheduled for a later tick (start_time) checks the contact when it starts
            if not problem and req.start_time == 0 and not self.hand_in_contact(req.hand):
                problem = self.contact_problem(req.hand)
            if not problem and self.busy:
                problem = "an estimation is already running; wait for its result"
            if not problem and req.start_time > 0 and req.start_time < self.latest_tick_time - 1e-9:
                problem = (f"start_time {req.start_time:.3f} s is in the past (the newest sensor tick is at "
                           f"{self.latest_tick_time:.3f} s): give 0 (the next tick) or a later sim time")
            if problem:
                response.success, response.message = False, problem
                self.get_logger().warn(f"estimate rejected: {problem}")
                return response
            self.progress_every = max(1, int(round(1.0 / (float(self.get_parameter("dt").value)
                                                           * float(self.get_parameter("progress_rate").value)))))
            self.abort_reason, self.ticks_in_run, self.last_output = "", 0, None
            self.dropped_at_start = self.assembler.dropped
            self.finished.clear()
            self.started.clear()
            self.last_tick_wall = time.monotonic()
            self.run = _PendingRun(req)   # the first complete sensor tick (at or after start_time) starts it
            self.busy = True              # until the response is sent
        self.get_logger().info(f"estimating friction at the {req.hand} hand: F_N,d {req.normal_force} N, "
                               f"k {req.step} N per {req.step_period} s"
                               + (f", from t = {req.start_time:.3f} s" if req.start_time > 0 else ""))
        try:
            previous_mu = None
            if self.wait_while_running(self.started):   # in the calibration phase: F_T,d is still 0
                self.call_quietly(self.safeguard, SetBool.Request(data=True))
                previous_mu = self.get_controller_friction(req.hand)
                self.set_controller_friction(req.hand, float(self.get_parameter("probe_friction").value))
                self.wait_while_running(self.finished)
                self.call_quietly(self.safeguard, SetBool.Request(data=False))
            return self.respond(response, previous_mu)
        finally:
            with self.lock:
                self.busy = False

    def wait_while_running(self, event: threading.Event) -> bool:
        """Wait for `event` (the start or the end of the run); False if the run finished first.
        Aborts the run when no sensor tick has come for `sensor_timeout` s of wall time."""
        silence = float(self.get_parameter("sensor_timeout").value)
        while not event.wait(0.1):
            if self.finished.is_set():
                return False
            if time.monotonic() - self.last_tick_wall > silence or not rclpy.ok():
                with self.lock:
                    self.abort_reason = self.abort_reason or (
                        f"no sensor data for {silence:.0f} s: the simulation (or replay) stopped")
                    self.finished.set()
                return False
        return True

    def respond(self, response, previous_mu: float | None):
        out, run = self.last_output, self.run
        result = out.result if out is not None else None
        ok = (not self.abort_reason and result is not None and result.slip_detected
              and math.isfinite(result.mu_s))
        msg = FrictionEstimate(state=FrictionEstimate.SUCCEEDED if ok else FrictionEstimate.ABORTED)
        if out is not None and isinstance(run, EstimationRun):
            fill_estimate(self.stamped(msg, self.run_stamp_ns), run, out, *self.tick_counts())
        if ok:
            response.success, response.mu_s = True, float(result.mu_s)
            response.f_t_max, response.f_n_at_max = float(result.f_t_max), float(result.f_n_at_max)
            response.duration = float(result.duration)
            widened = self.set_controller_friction(run.request.hand, result.mu_s)
            response.message = (f"mu_s = {result.mu_s:.4f} (F_T,max {result.f_t_max:.3f} N at F_N "
                                f"{result.f_n_at_max:.3f} N); {widened}")
        else:
            why = self.abort_reason or (f"Algorithm 1 ended without slip ({result.reason})" if result else "no result")
            if not self.started.is_set():
                restored = "the controller's friction was not touched"
            elif previous_mu is not None:
                restored = self.set_controller_friction(run.request.hand, previous_mu) + " (unchanged)"
            else:
                restored = "the controller's previous friction is unknown (unchanged)"
            response.success, response.message = False, f"aborted: {why}; {restored}"
            response.mu_s = float(result.mu_s) if result is not None else math.nan
            response.duration = float(result.duration) if result is not None else 0.0
        msg.message, msg.mu_s = response.message, response.mu_s
        msg.phase = "done" if ok else "aborted"
        self.pub_result.publish(msg)
        used, dropped = self.tick_counts()
        self.get_logger().info(f"estimate: {response.message} ({used} sensor ticks, {dropped} dropped incomplete)")
        if dropped:
            self.get_logger().warn(f"{dropped} sensor ticks were incomplete (a message missing) and were "
                                   "skipped: the estimate may differ from an offline re-run of a recording")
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
    # threads: the service waits for the run while the executor serves the clients it calls
    return run_node("friction_estimator", FrictionEstimator, argv,
                    executor=lambda: MultiThreadedExecutor(num_threads=4))


if __name__ == "__main__":
    sys.exit(main())

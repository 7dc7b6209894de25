"""comms_manager: the hardware stand-in (thesis 3.2.2), a PyBullet world over DDS.

Owns time. Each tick k it publishes the sensors, as the robot's hardware reports them under the
sensor profile (escher_core/sim/hardware: `ideal` passes the simulator's readings through,
`realistic` quantises the encoders and adds the F/T, IMU and effort errors; the profile's model
error perturbs the simulated robot's masses while every node keeps the nominal URDF), stamped
with the tick's sim time t_k (and /clock at `clock_rate`, 100 Hz by default: a node's ROS time
has 10 ms resolution, the stamps 1 ms), then
(lockstep, the default) waits for the effort command answering the previous tick's stamp t_(k-1)
and steps the physics from t_k to t_(k+1) with it: one control period of latency, as on the real
robot, which lets the controller compute tick k while the physics steps (a pipeline, not a serial
chain), and a run stays deterministic because the wait is for that one command. Until a controller
has sent a valid command, or while joint hold is forced, the robot is held by joint PD to the
nominal stance (stand-prep) and the loop does not wait (so a slow controller may miss states then:
once it commands, a command answering a later tick than the awaited one means it never got that
one, and the later command drives the step instead of a stall). In lockstep a slow controller is waited
for; one whose command publisher has gone is dropped after `command_timeout` s (wall time), one
that is matched but silent for STALL_TIMEOUTS times that, and the robot goes back to joint hold:
of the posture it is in, with the last command as feedforward (drop_controller), until a
controller commands again. In lockstep the physics waits meanwhile, so the hold drives the very
next step after the last command's.

The Imu message carries the covariances of the sensor model (escher_core/sim/hardware/covariance.py:
the per-sample noise variances; the orientation's grows with the yaw drift of the IMU's own filter).

Names (escher_core.topics, relative; /clock absolute): published /clock, joint_states,
left_ankle_ft/wrench, right_ankle_ft/wrench, pelvis_imu/imu; for tests and plots only:
ground_truth/pelvis/odom (the true floating base; the estimate, pelvis/odom, is the state
estimator's), ground_truth/{left,right}_hand/{wrench,slip_velocity,sliding,pose}, ground_truth/com.
Subscribed: ~/effort_commands (sensor_msgs/JointState: name + effort).
Services: ~/apply_wrench (escher_interfaces/ApplyWrench), ~/set_joint_hold (std_srvs/SetBool),
~/inject_fault (escher_interfaces/InjectFault, issue 18): a sensor topic silent, frozen, spiked or
losing a seeded random fraction of its messages for a time of sim time (escher_core/faults: the
filter acts on what is published, never on the physics), or the box moved / removed under the hand
(the one fault that acts on the PyBullet world).
Parameters: config/comms_manager.yaml.

Speed (the lockstep loop is serial with the controller): the wait for a command blocks on an rcl
wait set of the command subscription, the executor is spun only when a service request waits,
messages are built once and refilled, and a topic nobody subscribes to is not written.
"""
from __future__ import annotations

import dataclasses
import math
import sys
import time

import numpy as np
import rclpy
from escher_interfaces.srv import ApplyWrench, InjectFault
from geometry_msgs.msg import PointStamped, PoseStamped, Vector3Stamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Bool, Header
from std_srvs.srv import SetBool

from builtin_interfaces.msg import Time

from escher_core import messages, topics
from escher_core.faults import SensorFaults, check_fault
from escher_core.model import names
from escher_core.rotations import matrix_to_quat
from escher_core.sim.hardware import hardware_world
from escher_core.sim.disturbances import PushCode, PushRefused
from escher_core.sim.scenario import Scenario, load_scenario
from escher_ros.conversions import fill_quaternion, fill_vector, fill_wrench, float_array, time_from_seconds
from escher_ros.intake import ReadyWaiter, take
from escher_ros.node_main import run_node
from escher_ros.parameters import NodeParameters

NODE = topics.COMMS_MANAGER

# reliable with 1 s of history at 1 kHz: a subscriber held up by machine load (the bag recorder)
# gets the messages resent instead of losing them
SENSOR_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                        depth=1000, durability=DurabilityPolicy.VOLATILE)
COMMAND_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10)
# lockstep: a controller whose publisher is still matched is waited for this many command_timeouts
STALL_TIMEOUTS = 30


def publish_if_heard(publisher, msg) -> None:
    """Publish unless no subscription is matched: the topics are volatile, so nobody could ever
    receive it (a DDS write costs 10-40 us even then, measured in the lockstep loop)."""
    if publisher.get_subscription_count():
        publisher.publish(msg)


def scenario_with_overrides(p: dict) -> Scenario:
    """The scenario file, with the box friction overridden by the box_mu_s / box_mu_k parameters
    and the robot moved along x by robot_x_offset."""
    scenario = load_scenario(p["scenario"])
    dx = float(p["robot_x_offset"])
    if dx:
        scenario = dataclasses.replace(scenario, base_xy=(scenario.base_xy[0] + dx, scenario.base_xy[1]))
    mu_s, mu_k = float(p["box_mu_s"]), float(p["box_mu_k"])
    if mu_s <= 0 and mu_k <= 0:
        return scenario
    if scenario.box is None:
        raise ValueError(f"scenario '{scenario.name}' has no box: box_mu_s/box_mu_k cannot apply")
    mu_s = mu_s if mu_s > 0 else scenario.box.mu_s
    mu_k = mu_k if mu_k > 0 else scenario.box.mu_k
    if not (math.isfinite(mu_s) and math.isfinite(mu_k)) or mu_k > mu_s:
        raise ValueError(f"box friction needs finite 0 < mu_k <= mu_s, got mu_s={mu_s} mu_k={mu_k}")
    return dataclasses.replace(scenario, box=dataclasses.replace(scenario.box, mu_s=mu_s, mu_k=mu_k))


class CommsManager(Node):
    def __init__(self) -> None:
        super().__init__(NODE)
        # clock_rate: every node with use_sim_time takes each /clock through its executor (0.2-0.9 ms
        # of CPU apiece, tools/bench_graph.py); the nodes time their work by the sensor stamps
        p = NodeParameters(self).values
        if p["control_rate"] > p["physics_rate"]:
            raise ValueError(f"need control_rate <= physics_rate, got control_rate={p['control_rate']} "
                             f"physics_rate={p['physics_rate']}")
        self.params = p
        self.world, self.hardware, model_error = hardware_world(
            scenario_with_overrides(p), p["sensors"] or None, None if p["sensor_seed"] < 0 else p["sensor_seed"],
            sample_period=1.0 / p["control_rate"], gui=p["gui"], physics_rate=p["physics_rate"],
            solver_iterations=int(p["solver_iterations"]) or None)
        self.joint_names = list(self.world.joint_names)
        self.substeps = max(1, int(round(p["physics_rate"] / p["control_rate"])))
        self.forced_hold = bool(p["joint_hold"])
        self.controller_active = False
        self.pending: dict[int, np.ndarray] = {}   # stamp ns -> efforts
        self.last_command_wall = 0.0
        self.last_efforts: np.ndarray | None = None
        self.rejected = 0
        self.faults = SensorFaults()
        self.faulted_ticks: set[int] = set()   # stamps (ns) at which a fault dropped a sensor message
        self.applied: np.ndarray | None = None  # the efforts of the last step a command drove
        self.drop_hold: tuple | None = None     # (posture rad, feedforward N m) held since a controller's drop

        self.pub_clock = self.create_publisher(Clock, topics.CLOCK, SENSOR_QOS)
        self.pub_joints = self.create_publisher(JointState, topics.JOINT_STATES, SENSOR_QOS)
        self.pub_ft = {f: self.create_publisher(WrenchStamped, topics.ANKLE_FT[f], SENSOR_QOS) for f in names.FEET}
        self.pub_imu = self.create_publisher(Imu, topics.IMU, SENSOR_QOS)
        self.pub_gt_odom = self.create_publisher(Odometry, topics.GROUND_TRUTH_ODOMETRY, SENSOR_QOS)
        self.pub_gt_wrench = {h: self.create_publisher(WrenchStamped, topics.ground_truth_hand(h, "wrench"),
                                                       SENSOR_QOS) for h in names.HANDS}
        self.pub_gt_slip = {h: self.create_publisher(Vector3Stamped, topics.ground_truth_hand(h, "slip_velocity"),
                                                     SENSOR_QOS) for h in names.HANDS}
        self.pub_gt_sliding = {h: self.create_publisher(Bool, topics.ground_truth_hand(h, "sliding"), SENSOR_QOS)
                               for h in names.HANDS}
        self.pub_gt_pose = {h: self.create_publisher(PoseStamped, topics.ground_truth_hand(h, "pose"), SENSOR_QOS)
                            for h in names.HANDS}
        self.pub_gt_com = self.create_publisher(PointStamped, topics.GROUND_TRUTH_COM, SENSOR_QOS)
        # taken directly in the loop (poll_commands): far cheaper than an executor spin per tick
        self.command_sub = self.create_subscription(JointState, topics.private(NODE, topics.EFFORT_COMMANDS),
                                                    self.on_command, COMMAND_QOS)
        self.command_waiter = ReadyWaiter(self, subscriptions=[self.command_sub])
        self.make_messages()
        self.ground_truth_every = self.ticks_per_period(p["ground_truth_rate"])
        self.spin_every = self.ticks_per_period(p["service_rate"])
        self.clock_every = self.ticks_per_period(p["clock_rate"])
        self.tick = 0
        self.create_service(ApplyWrench, topics.private(NODE, topics.APPLY_WRENCH), self.on_apply_wrench)
        self.create_service(SetBool, topics.private(NODE, topics.SET_JOINT_HOLD), self.on_set_joint_hold)
        self.create_service(InjectFault, topics.private(NODE, topics.INJECT_FAULT), self.on_inject_fault)
        # the executor is spun only when a request (ours or a parameter service's) is waiting, and
        # once per second of sim time for the rest (QoS event callbacks)
        self.service_waiter = ReadyWaiter(self, services=self.services)
        self.full_spin_every = self.ticks_per_period(1.0)
        hw = self.hardware
        error = ("" if model_error is None else
                 f", model error: mass {model_error.nominal_mass:.2f} -> {model_error.perturbed_mass:.2f} kg")
        self.get_logger().info(
            f"scenario '{p['scenario']}', sensors '{hw.profile.name}' (seed {hw.seed}{error}), physics "
            f"{p['physics_rate']:.0f} Hz, control {p['control_rate']:.0f} Hz, "
            f"{'lockstep' if p['lockstep'] else 'real time'}; robot in joint hold until a controller commands")

    def ticks_per_period(self, rate_hz: float) -> int:
        """Control ticks between two events at `rate_hz` (Hz of sim time; at least every tick)."""
        return max(1, int(round(self.params["control_rate"] / max(rate_hz, 1e-9))))

    # --- commands --------------------------------------------------------------------------
    def on_command(self, msg: JointState) -> None:
        efforts, reason = self.validate_command(msg)
        if efforts is None:
            self.rejected += 1
            self.get_logger().warn(f"effort command dropped: {reason}", throttle_duration_sec=1.0)
            return
        self.pending[messages.stamp_nanoseconds(msg)] = efforts
        self.last_command_wall = time.monotonic()
        if not self.controller_active and not self.forced_hold:
            self.controller_active = True
            self.drop_hold = None
            self.get_logger().info("controller connected: leaving joint hold")

    def poll_commands(self) -> None:
        """Take every queued effort command without an executor spin."""
        while (msg := take(self.command_sub)) is not None:
            self.on_command(msg)

    def validate_command(self, msg: JointState) -> tuple[np.ndarray | None, str]:
        """Efforts in world joint order, or None and why the command is malformed (the world's
        one effort-command check, escher_core/sim/efforts.py)."""
        try:
            return self.world.check_efforts(msg.effort, msg.name), ""
        except ValueError as err:
            return None, str(err)

    def on_set_joint_hold(self, request, response):
        self.forced_hold = bool(request.data)
        if self.forced_hold:
            self.controller_active = False
        response.success = True
        response.message = "joint hold forced" if self.forced_hold else "joint hold released: a controller may command"
        return response

    def on_apply_wrench(self, request, response):
        """ApplyWrench: the code (PushCode, the .srv's constants) says why not; a service push lasts > 0 s."""
        f, tq = request.wrench.force, request.wrench.torque
        if not request.duration > 0:
            code, message = PushCode.INVALID_WRENCH, f"duration must be finite and > 0 s, got {request.duration}"
        else:
            try:
                self.world.apply_wrench(request.link, [f.x, f.y, f.z], [tq.x, tq.y, tq.z], request.duration)
                code, message = PushCode.OK, f"applying to '{request.link}' for {request.duration} s"
            except PushRefused as err:
                code, message = err.code, str(err)
        response.success, response.code, response.message = code == PushCode.OK, int(code), message
        return response

    def on_inject_fault(self, request, response):
        """InjectFault: from the next tick on (sim time); a refusal says which field and what is accepted."""
        start = self.world.time + 1.0 / self.params["control_rate"]
        try:
            fault = check_fault(request.kind, request.target, start, request.duration, request.magnitude,
                                request.fraction, request.seed)
            if fault.kind == "box_moved":
                self.world.move_box((fault.magnitude, 0.0, 0.0))
            elif fault.kind == "box_removed":
                self.world.remove_box()
            else:
                self.faults.add(fault)
        except ValueError as err:
            response.success, response.message = False, str(err)
            return response
        response.success, response.start = True, start
        response.message = (f"{fault.kind} on {fault.target} from t = {start:.3f} s"
                            + (f" for {fault.duration} s" if fault.duration else ""))
        self.get_logger().warn(f"fault injected: {response.message}")
        return response

    # --- sensors ---------------------------------------------------------------------------
    def make_messages(self) -> None:
        """The published messages, built once (frame ids, joint names); each tick refills them."""
        self.msg_clock = Clock()
        self.msg_gt_odom = Odometry(header=Header(frame_id=names.WORLD_FRAME), child_frame_id=names.BASE_FRAME)
        self.msg_ft = {f: WrenchStamped(header=Header(frame_id=names.ANKLE_FT_FRAMES[f])) for f in names.FEET}
        # covariances from the sensor model (escher_core/sim/hardware/covariance.py, REP 145)
        self.imu_covariance = self.hardware.imu_covariance()
        self.msg_imu = Imu(header=Header(frame_id=names.IMU_FRAME),
                           linear_acceleration_covariance=self.imu_covariance.linear_acceleration,
                           angular_velocity_covariance=self.imu_covariance.angular_velocity)
        self.msg_joints = JointState(name=self.joint_names)
        self.msg_gt_wrench = {h: WrenchStamped(header=Header(frame_id=names.CONTACT_FRAMES[h])) for h in names.HANDS}
        self.msg_gt_slip = {h: Vector3Stamped(header=Header(frame_id=names.CONTACT_FRAMES[h])) for h in names.HANDS}
        self.msg_gt_pose = {h: PoseStamped(header=Header(frame_id=names.WORLD_FRAME)) for h in names.HANDS}
        self.msg_gt_com = PointStamped(header=Header(frame_id=names.WORLD_FRAME))

    def publish_sensors(self) -> None:
        t = time_from_seconds(self.world.time)
        if self.tick % self.clock_every == 0:
            self.msg_clock.clock = t
            publish_if_heard(self.pub_clock, self.msg_clock)
        r = self.hardware.read()     # what the hardware reports of this tick (the profile's sensors)

        now = self.world.time
        faulted = self.faults.apply     # every message (a frozen fault repeats the last one before it)
        dropped = sum(self.faults.dropped.values())
        for foot in names.FEET:
            wrench = faulted(topics.ANKLE_FT[foot], now, np.concatenate(r.ft[names.SIDE_OF[foot]]))
            if wrench is None:
                continue
            msg = self.msg_ft[foot]
            msg.header.stamp = t
            fill_wrench(msg.wrench, wrench[:3], wrench[3:])
            publish_if_heard(self.pub_ft[foot], msg)

        reading = r.imu
        values = faulted(topics.IMU, now, np.concatenate([reading.specific_force, reading.angular_velocity,
                                                          reading.orientation]))
        if values is not None:
            imu = self.msg_imu
            imu.header.stamp = t
            fill_vector(imu.linear_acceleration, values[0:3])
            fill_vector(imu.angular_velocity, values[3:6])
            fill_quaternion(imu.orientation, values[6:10])
            imu.orientation_covariance = self.imu_covariance.orientation(self.hardware.imu_aligned_for)
            publish_if_heard(self.pub_imu, imu)

        # joint states after the sensors a controller may use: a controller answers a tick once it
        # has them
        n = len(self.joint_names)
        values = faulted(topics.JOINT_STATES, now, np.concatenate([r.joint_position, r.joint_velocity,
                                                                   r.joint_effort]))
        if values is not None:
            js = self.msg_joints
            js.header.stamp = t
            js.position = float_array(values[:n])
            js.velocity = float_array(values[n:2 * n])
            js.effort = float_array(values[2 * n:])
            publish_if_heard(self.pub_joints, js)

        if sum(self.faults.dropped.values()) > dropped:
            self.faulted_ticks = {k for k in self.faulted_ticks if k > int(round(now * 1e9)) - 10_000_000}
            self.faulted_ticks.add(int(round(now * 1e9)))

        # ground truth (tests and plots only) after: built while the controller computes
        if self.tick % self.ground_truth_every == 0:
            self.publish_ground_truth(t)

    def publish_ground_truth(self, t: Time) -> None:
        state = self.world.state()
        odom = self.msg_gt_odom
        odom.header.stamp = t
        fill_vector(odom.pose.pose.position, state.q[0:3])
        fill_quaternion(odom.pose.pose.orientation, state.q[3:7])
        fill_vector(odom.twist.twist.linear, state.v[0:3])
        fill_vector(odom.twist.twist.angular, state.v[3:6])
        publish_if_heard(self.pub_gt_odom, odom)
        truth = self.world.ground_truth()
        for hand in names.HANDS:
            palm = truth.palms[names.SIDE_OF[hand]]
            w = self.msg_gt_wrench[hand]
            w.header.stamp = t
            fill_wrench(w.wrench, palm.force, palm.torque)
            publish_if_heard(self.pub_gt_wrench[hand], w)
            s = self.msg_gt_slip[hand]
            s.header.stamp = t
            fill_vector(s.vector, palm.slip_velocity)
            publish_if_heard(self.pub_gt_slip[hand], s)
            publish_if_heard(self.pub_gt_sliding[hand], Bool(data=bool(palm.sliding)))
            if self.pub_gt_pose[hand].get_subscription_count():
                pose = self.msg_gt_pose[hand]
                pose.header.stamp = t
                fill_vector(pose.pose.position, palm.position)
                fill_quaternion(pose.pose.orientation, matrix_to_quat(palm.rotation))
                self.pub_gt_pose[hand].publish(pose)
        com = self.msg_gt_com
        com.header.stamp = t
        fill_vector(com.point, truth.com)
        publish_if_heard(self.pub_gt_com, com)

    # --- the loop --------------------------------------------------------------------------
    def wait_for_command(self, stamp_ns: int, patience: float | None = None) -> np.ndarray | None:
        """Block until the command answering `stamp_ns` arrives; None when the controller is dropped.

        A slow controller is never dropped in lockstep: while its publisher is matched the wait
        goes on (a warning every `command_timeout` s of wall time) up to STALL_TIMEOUTS times
        `command_timeout`; a controller whose publisher has gone is dropped after `command_timeout`.
        With `patience` (s of wall time: a fault dropped a sensor message of that tick or the next,
        so the answer may never come) the last applied command drives the step after that long."""
        timeout = float(self.params["command_timeout"])
        warned = 0
        waited_from = time.monotonic()
        while rclpy.ok():
            self.poll_commands()
            if stamp_ns in self.pending:
                return self.pending.pop(stamp_ns)
            skipped = self.answer_after(stamp_ns)
            if skipped is not None:
                return skipped
            if self.forced_hold or not self.controller_active:
                return None
            if patience is not None and time.monotonic() - waited_from > patience and self.applied is not None:
                return self.applied
            silent = time.monotonic() - self.last_command_wall
            gone = self.command_sub.get_publisher_count() == 0
            if silent > (timeout if gone else STALL_TIMEOUTS * timeout):
                self.drop_controller("its command publisher is gone" if gone else "it is matched but stalled",
                                     silent)
                return None
            if silent > (warned + 1) * timeout:
                warned += 1
                self.get_logger().warn(f"waiting {silent:.1f} s for the command answering t = {stamp_ns * 1e-9:.3f} s "
                                       "(lockstep: a slow controller is waited for)")
            self.command_waiter.wait(min(max(timeout, 0.0), 0.01))   # short slices: rclpy.ok() stays watched
        return None

    def drop_controller(self, why: str, silent: float) -> None:
        """Back to joint hold, of the posture the robot is in, with the last command as feedforward
        (issue 18: a controller that went away leaves the robot as it held it, not pulled to
        stand-prep: a palm on a box stays there, and the switch has no torque jump)."""
        self.controller_active = False
        last = self.applied if self.applied is not None else self.last_efforts
        self.drop_hold = (self.world.joint_positions(), None if last is None else last.copy())
        self.get_logger().warn(f"no effort command for {silent:.2f} s ({why}): controller dropped, robot in "
                               "joint hold of its current posture (the last command as feedforward)")

    def hold_efforts(self) -> np.ndarray:
        """The joint hold: of the posture at a controller's drop, else stand-prep."""
        if self.drop_hold is None or self.forced_hold:
            return self.world.joint_hold_efforts()
        return self.world.joint_hold_efforts(*self.drop_hold)

    def answer_after(self, stamp_ns: int) -> np.ndarray | None:
        """The command answering the first tick after `stamp_ns`, if one has come (it stays pending:
        it answers that later tick too). A controller answers its ticks in order, so such a command
        means it never got `stamp_ns`: while the loop free-ran in joint hold, a reliable keep-last
        writer can overwrite states a slow reader had not taken yet, and waiting for that tick's
        answer would stall the loop until the controller is dropped."""
        later = [k for k in self.pending if k > stamp_ns]
        if not later:
            return None
        first = min(later)
        self.get_logger().info(f"no command will answer t = {stamp_ns * 1e-9:.3f} s (the controller never got "
                               f"that state): the one answering t = {first * 1e-9:.3f} s drives the step",
                               throttle_duration_sec=1.0)
        return self.pending[first]

    def destroy_node(self) -> None:
        self.command_waiter.destroy()
        self.service_waiter.destroy()
        super().destroy_node()

    def run(self, executor: SingleThreadedExecutor) -> None:
        lockstep = bool(self.params["lockstep"])
        duration = float(self.params["duration"])
        wall_start, sim_start = time.monotonic(), self.world.time
        previous_ns = None          # the tick whose command drives this step (lockstep)
        while rclpy.ok() and (duration <= 0 or self.world.time - sim_start < duration - 1e-9):
            stamp_ns = int(round(self.world.time * 1e9))
            self.publish_sensors()
            if ((self.tick % self.spin_every == 0 and self.service_waiter.wait(0.0))
                    or self.tick % self.full_spin_every == 0):
                executor.spin_once(timeout_sec=0.0)   # services, parameters, QoS events
            self.poll_commands()
            self.tick += 1
            efforts = None
            if self.controller_active and not self.forced_hold:
                if lockstep:
                    # one control period of latency, as on the robot: the command answering the
                    # previous tick's sensors drives this step, so the controller computes tick k
                    # while the physics steps from tick k to k + 1
                    answered = previous_ns if previous_ns is not None else stamp_ns
                    # a fault that dropped a message of this tick or the last may leave it unanswered
                    faulted = answered in self.faulted_ticks or stamp_ns in self.faulted_ticks
                    efforts = self.wait_for_command(answered, self.params["fault_patience"] if faulted else None)
                    self.applied = efforts
                    keep_after = answered
                elif self.pending:
                    efforts = self.pending[max(self.pending)]
                    self.last_efforts = efforts
                    keep_after = stamp_ns
                else:
                    efforts = self.last_efforts
                    keep_after = stamp_ns
                # stale commands (older ticks) are never applied
                self.pending = {k: e for k, e in self.pending.items() if k > keep_after}
            previous_ns = stamp_ns
            for _ in range(self.substeps):
                self.world.step(efforts if efforts is not None else self.hold_efforts())
            if not lockstep:  # free-running real time
                lag = (self.world.time - sim_start) - (time.monotonic() - wall_start)
                if lag > 0:
                    time.sleep(lag)


def main(argv: list[str] | None = None) -> int:
    return run_node(NODE, CommsManager, argv, spin=lambda node, executor: node.run(executor))


if __name__ == "__main__":
    sys.exit(main())

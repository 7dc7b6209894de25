"""comms_manager: the hardware stand-in (thesis 3.2.2), a PyBullet world over DDS.

Owns time. Each tick it publishes /clock and the sensors stamped with the tick's sim time, then
(lockstep, the default) waits for the effort command answering that stamp before it steps the
physics, so a run is deterministic and as fast as the machine allows. Until a controller has
sent a valid command, or while joint hold is forced, the robot is held by joint PD to the
nominal stance (stand-prep) and the loop does not wait. A controller that falls silent for
`command_timeout` s (wall time) is dropped with a warning and the robot goes back to joint hold.

Topics (published): /clock, /joint_states, /left_ankle_ft/wrench, /right_ankle_ft/wrench,
/pelvis_imu/imu, /pelvis/odom, /ground_truth/{left,right}_hand/wrench, .../slip_velocity,
.../sliding, /ground_truth/com (for tests and plots only).
Subscribed: /comms_manager/effort_commands (sensor_msgs/JointState: name + effort).
Services: ~/apply_wrench (escher_interfaces/ApplyWrench), ~/set_joint_hold (std_srvs/SetBool).
"""
from __future__ import annotations

import dataclasses
import math
import sys
import time

import numpy as np
import rclpy
from builtin_interfaces.msg import Time
from escher_interfaces.srv import ApplyWrench
from geometry_msgs.msg import PointStamped, Vector3Stamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Bool
from std_srvs.srv import SetBool

from escher_core.sim.scenario import Scenario, load_scenario
from escher_core.sim.world import EscherWorld

# reliable with 1 s of history at 1 kHz: a subscriber held up by machine load (the bag recorder)
# gets the messages resent instead of losing them
SENSOR_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST,
                        depth=1000, durability=DurabilityPolicy.VOLATILE)
COMMAND_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10)
HANDS = ("left", "right")


def to_time(t: float) -> Time:
    """Sim time t (s) as builtin_interfaces/Time, rounded to the nanosecond."""
    ns = int(round(t * 1e9))
    return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def fill_vector(target, values) -> None:
    target.x, target.y, target.z = (float(values[0]), float(values[1]), float(values[2]))


def fill_quaternion(target, xyzw) -> None:
    target.x, target.y, target.z, target.w = (float(v) for v in xyzw)


def scenario_with_overrides(p: dict) -> Scenario:
    """The scenario file, with the box friction overridden by the box_mu_s / box_mu_k parameters."""
    scenario = load_scenario(p["scenario"])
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
        super().__init__("comms_manager")
        self.declare_parameter("scenario", "box")
        self.declare_parameter("gui", False)
        self.declare_parameter("physics_rate", 1000.0)   # Hz
        self.declare_parameter("control_rate", 1000.0)   # Hz; sensors are published at this rate
        self.declare_parameter("lockstep", True)
        self.declare_parameter("command_timeout", 1.0)   # s of wall time before the controller is dropped
        self.declare_parameter("joint_hold", False)      # force stand-prep joint hold
        # PyBullet solver iterations with the box (stick-slip): 100 holds the stick limit to 0.04%
        # (tests/test_stick_slip.py measures 200: 0.02%) at about twice the speed of 200
        self.declare_parameter("solver_iterations", 100)
        self.declare_parameter("box_mu_s", 0.0)           # > 0 overrides the scenario's box mu_s
        self.declare_parameter("box_mu_k", 0.0)           # > 0 overrides the scenario's box mu_k
        self.declare_parameter("duration", 0.0)          # s of sim time to run; 0 runs until shutdown
        self.declare_parameter("ground_truth_rate", 100.0)  # Hz (at most the control rate)
        self.declare_parameter("service_rate", 50.0)     # Hz of sim time at which services are served
        p = {name: self.get_parameter(name).value for name in
             ("scenario", "gui", "physics_rate", "control_rate", "lockstep", "command_timeout",
              "joint_hold", "duration", "ground_truth_rate", "service_rate", "box_mu_s", "box_mu_k", "solver_iterations")}
        if p["physics_rate"] <= 0 or p["control_rate"] <= 0 or p["control_rate"] > p["physics_rate"]:
            raise ValueError(f"need 0 < control_rate <= physics_rate, got control_rate={p['control_rate']} "
                             f"physics_rate={p['physics_rate']}")
        self.params = p
        self.world = EscherWorld(scenario_with_overrides(p), gui=p["gui"], physics_rate=p["physics_rate"],
                                 solver_iterations=int(p["solver_iterations"]) or None)
        self.joint_names = list(self.world.joint_names)
        self.joint_index = {n: i for i, n in enumerate(self.joint_names)}
        self.substeps = max(1, int(round(p["physics_rate"] / p["control_rate"])))
        self.forced_hold = bool(p["joint_hold"])
        self.controller_active = False
        self.pending: dict[int, np.ndarray] = {}   # stamp ns -> efforts
        self.last_command_wall = 0.0
        self.last_efforts: np.ndarray | None = None
        self.rejected = 0

        self.pub_clock = self.create_publisher(Clock, "/clock", SENSOR_QOS)
        self.pub_joints = self.create_publisher(JointState, "/joint_states", SENSOR_QOS)
        self.pub_ft = {s: self.create_publisher(WrenchStamped, f"/{s}_ankle_ft/wrench", SENSOR_QOS)
                       for s in ("left", "right")}
        self.pub_imu = self.create_publisher(Imu, "/pelvis_imu/imu", SENSOR_QOS)
        self.pub_odom = self.create_publisher(Odometry, "/pelvis/odom", SENSOR_QOS)
        self.pub_gt_wrench = {h: self.create_publisher(WrenchStamped, f"/ground_truth/{h}_hand/wrench", SENSOR_QOS)
                              for h in HANDS}
        self.pub_gt_slip = {h: self.create_publisher(Vector3Stamped, f"/ground_truth/{h}_hand/slip_velocity",
                                                     SENSOR_QOS) for h in HANDS}
        self.pub_gt_sliding = {h: self.create_publisher(Bool, f"/ground_truth/{h}_hand/sliding", SENSOR_QOS)
                               for h in HANDS}
        self.pub_gt_com = self.create_publisher(PointStamped, "/ground_truth/com", SENSOR_QOS)
        # taken directly in the loop (poll_commands): far cheaper than an executor spin per tick
        self.command_sub = self.create_subscription(JointState, "/comms_manager/effort_commands",
                                                    self.on_command, COMMAND_QOS)
        self.ground_truth_every = max(1, int(round(p["control_rate"] / max(p["ground_truth_rate"], 1e-9))))
        self.spin_every = max(1, int(round(p["control_rate"] / max(p["service_rate"], 1e-9))))
        self.tick = 0
        self.create_service(ApplyWrench, "~/apply_wrench", self.on_apply_wrench)
        self.create_service(SetBool, "~/set_joint_hold", self.on_set_joint_hold)
        self.get_logger().info(
            f"scenario '{p['scenario']}', physics {p['physics_rate']:.0f} Hz, control {p['control_rate']:.0f} Hz, "
            f"{'lockstep' if p['lockstep'] else 'real time'}; robot in joint hold until a controller commands")

    # --- commands --------------------------------------------------------------------------
    def on_command(self, msg: JointState) -> None:
        efforts, reason = self.validate_command(msg)
        if efforts is None:
            self.rejected += 1
            self.get_logger().warn(f"effort command dropped: {reason}", throttle_duration_sec=1.0)
            return
        stamp = msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec
        self.pending[stamp] = efforts
        self.last_command_wall = time.monotonic()
        if not self.controller_active and not self.forced_hold:
            self.controller_active = True
            self.get_logger().info("controller connected: leaving joint hold")

    def poll_commands(self) -> None:
        """Take every queued effort command without an executor spin."""
        while True:
            with self.command_sub.handle:
                taken = self.command_sub.handle.take_message(JointState, False)
            if taken is None:
                return
            self.on_command(taken[0])

    def validate_command(self, msg: JointState) -> tuple[np.ndarray | None, str]:
        """Efforts in world joint order, or None and why the command is malformed."""
        if len(msg.name) != len(msg.effort):
            return None, f"{len(msg.name)} names but {len(msg.effort)} efforts"
        unknown = [n for n in msg.name if n not in self.joint_index]
        if unknown:
            return None, f"unknown joints {unknown[:3]} (accepted: the {len(self.joint_names)} joints of /joint_states)"
        if len(set(msg.name)) != len(self.joint_names):
            return None, f"command names {len(set(msg.name))} distinct joints, all {len(self.joint_names)} are required"
        values = np.asarray(msg.effort, dtype=float)
        if not np.all(np.isfinite(values)):
            return None, "efforts contain NaN or infinity"
        efforts = np.zeros(len(self.joint_names))
        efforts[[self.joint_index[n] for n in msg.name]] = values
        return efforts, ""

    def on_set_joint_hold(self, request, response):
        self.forced_hold = bool(request.data)
        if self.forced_hold:
            self.controller_active = False
        response.success = True
        response.message = "joint hold forced" if self.forced_hold else "joint hold released: a controller may command"
        return response

    def on_apply_wrench(self, request, response):
        f, tq = request.wrench.force, request.wrench.torque
        values = [f.x, f.y, f.z, tq.x, tq.y, tq.z, request.duration]
        if not all(math.isfinite(v) for v in values) or request.duration <= 0:
            response.success, response.message = False, "wrench and duration must be finite, duration > 0 s"
            return response
        try:
            self.world.apply_wrench(request.link, np.array(values[:3]), np.array(values[3:6]), request.duration)
        except ValueError as err:
            response.success, response.message = False, str(err)
            return response
        response.success, response.message = True, f"applying to '{request.link}' for {request.duration} s"
        return response

    # --- sensors ---------------------------------------------------------------------------
    def publish_sensors(self) -> None:
        t = to_time(self.world.time)
        self.pub_clock.publish(Clock(clock=t))
        state = self.world.state()
        q, v, effort = state.q, state.v, state.tau

        odom = Odometry()
        odom.header.stamp, odom.header.frame_id, odom.child_frame_id = t, "world", "pelvis"
        fill_vector(odom.pose.pose.position, q[0:3])
        fill_quaternion(odom.pose.pose.orientation, q[3:7])
        fill_vector(odom.twist.twist.linear, v[0:3])
        fill_vector(odom.twist.twist.angular, v[3:6])
        self.pub_odom.publish(odom)

        for side in ("left", "right"):
            force, torque = self.world.ankle_wrench(side)
            msg = WrenchStamped()
            msg.header.stamp, msg.header.frame_id = t, f"{side[0]}_ankle_ft"
            fill_vector(msg.wrench.force, force)
            fill_vector(msg.wrench.torque, torque)
            self.pub_ft[side].publish(msg)

        reading = self.world.imu()
        imu = Imu()
        imu.header.stamp, imu.header.frame_id = t, "pelvis_imu"
        fill_vector(imu.linear_acceleration, reading.specific_force)
        fill_vector(imu.angular_velocity, reading.angular_velocity)
        fill_quaternion(imu.orientation, reading.orientation)
        self.pub_imu.publish(imu)

        if self.tick % self.ground_truth_every == 0:
            self.publish_ground_truth(t)

        # joint states last: a controller answers a tick once it has them
        js = JointState()
        js.header.stamp = t
        js.name = self.joint_names
        js.position = q[7:].tolist()
        js.velocity = v[6:].tolist()
        js.effort = effort.tolist()
        self.pub_joints.publish(js)

    def publish_ground_truth(self, t: Time) -> None:
        truth = self.world.ground_truth()
        for hand in HANDS:
            palm = truth.palms[hand]
            w = WrenchStamped()
            w.header.stamp, w.header.frame_id = t, f"{hand[0]}_palm"
            fill_vector(w.wrench.force, palm.force)
            fill_vector(w.wrench.torque, palm.torque)
            self.pub_gt_wrench[hand].publish(w)
            s = Vector3Stamped()
            s.header.stamp, s.header.frame_id = t, f"{hand[0]}_palm"
            fill_vector(s.vector, palm.slip_velocity)
            self.pub_gt_slip[hand].publish(s)
            self.pub_gt_sliding[hand].publish(Bool(data=bool(palm.sliding)))
        com = PointStamped()
        com.header.stamp, com.header.frame_id = t, "world"
        fill_vector(com.point, truth.com)
        self.pub_gt_com.publish(com)

    # --- the loop --------------------------------------------------------------------------
    def wait_for_command(self, executor: SingleThreadedExecutor, stamp_ns: int) -> np.ndarray | None:
        """Spin until the command answering `stamp_ns` arrives; None on timeout (controller dropped)."""
        timeout = float(self.params["command_timeout"])
        while rclpy.ok():
            if stamp_ns in self.pending:
                return self.pending.pop(stamp_ns)
            if self.forced_hold:
                return None
            if not self.controller_active:
                return None
            if time.monotonic() - self.last_command_wall > timeout:
                self.controller_active = False
                self.get_logger().warn(
                    f"no effort command for {timeout:.2f} s: controller dropped, robot back in joint hold")
                return None
            time.sleep(2e-5)
            self.poll_commands()
        return None

    def run(self, executor: SingleThreadedExecutor) -> None:
        lockstep = bool(self.params["lockstep"])
        duration = float(self.params["duration"])
        wall_start, sim_start = time.monotonic(), self.world.time
        while rclpy.ok() and (duration <= 0 or self.world.time - sim_start < duration - 1e-9):
            stamp_ns = int(round(self.world.time * 1e9))
            self.publish_sensors()
            if self.tick % self.spin_every == 0:
                executor.spin_once(timeout_sec=0.0)   # services, parameters
            self.poll_commands()
            self.tick += 1
            efforts = None
            if self.controller_active and not self.forced_hold:
                if lockstep:
                    efforts = self.wait_for_command(executor, stamp_ns)
                elif self.pending:
                    efforts = self.pending[max(self.pending)]
                    self.last_efforts = efforts
                else:
                    efforts = self.last_efforts
                # stale commands (older ticks) are never applied
                self.pending = {k: e for k, e in self.pending.items() if k > stamp_ns}
            for _ in range(self.substeps):
                self.world.step(efforts if efforts is not None else self.world.joint_hold_efforts())
            if not lockstep:  # free-running real time
                lag = (self.world.time - sim_start) - (time.monotonic() - wall_start)
                if lag > 0:
                    time.sleep(lag)


def main(argv: list[str] | None = None) -> int:
    rclpy.init(args=argv if argv is not None else sys.argv)
    try:
        node = CommsManager()
    except (ValueError, FileNotFoundError) as err:
        print(f"comms_manager: {err}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        node.run(executor)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""EscherWorld: the ESCHER humanoid in PyBullet, torque controlled, with its sensors.

    world = EscherWorld("box")                      # config/scenario_box.yaml, DIRECT, 1 kHz
    for _ in range(1000):
        world.step(world.joint_hold_efforts())     # stand-prep joint hold
    q, v, tau = world.state()                       # Pinocchio convention
    f, t = world.ankle_wrench("left")               # sensors.py for the conventions
    imu = world.imu()
    gt = world.ground_truth()                       # tests and plots only

The world composes one module per concern: body.py (the robot's joints, frames and state; the
PyBullet inertial-frame vs URDF link-frame conversion), joint_hold.py (stand-prep PD), efforts.py
(the effort-command check), sensors.py (ankle F/T, IMU), stick_slip.py (palm friction),
disturbances.py (pushes), ground_truth.py (true palm wrenches, CoM). Postures come from
escher_core.model.postures, scenarios from scenario.py.

State convention (Pinocchio free-flyer, the `pelvis` LINK frame, not PyBullet's inertial frame):
q = [p_world (3), quat x y z w (4), joint angles (38)], v = [R^T v_world (3), R^T omega_world (3),
joint rates (38)], joints in `joint_names` order (URDF order, the same as Pinocchio's).
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
import pybullet as p

from escher_core import paths
from escher_core.model import postures
from escher_core.model.names import (ANKLE_FT_FRAMES, BASE_FRAME, CONTACT_FRAMES, FEET, HAND_LINKS, IMU_FRAME,
                                     SIDES, check_side, foot, hand)
from escher_core.rotations import quat_to_matrix
from escher_core.sim.body import RobotBody
from escher_core.sim.client import PhysicsClient
from escher_core.sim.disturbances import Disturbances
from escher_core.sim.efforts import EffortCheck
from escher_core.sim.ground_truth import GroundTruth, GroundTruthReader
from escher_core.sim.joint_hold import JointHold
from escher_core.sim.scenario import Scenario, load_scenario
from escher_core.sim.sensors import AnkleForceTorque, ImuReading, PelvisImu
from escher_core.sim.stick_slip import StickSlipContact


@dataclass(frozen=True)
class SimState:
    q: np.ndarray  # (45,) Pinocchio configuration
    v: np.ndarray  # (44,) Pinocchio velocity
    tau: np.ndarray  # (38,) joint efforts applied in the last step, N*m
    time: float  # s


class EscherWorld(PhysicsClient):
    """The ESCHER humanoid, ground and (per scenario) the box, in one PyBullet client."""

    def __init__(self, scenario: str | Path | Scenario = "box", gui: bool = False,
                 physics_rate: float = 1000.0, urdf: str | Path | None = None,
                 solver_iterations: int | None = None):
        """scenario: a name (config/scenario_<name>.yaml), a .yaml path or a Scenario; gui: open a
        PyBullet window; physics_rate: Hz (time step 1/physics_rate s); urdf: another robot file;
        solver_iterations: PyBullet solver iterations when the box (stick-slip) is present, default
        stick_slip.DEFAULT_SOLVER_ITERATIONS (200, what its exact stick limit was measured with;
        it makes a box step ~3x slower than a standing-only step)."""
        # below 500 Hz the explicit joint-hold PD cannot hold the stiff stance (measured: falls at 250)
        if not (isinstance(physics_rate, (int, float)) and 500.0 <= physics_rate <= 20000.0):
            raise ValueError(f"physics_rate must be a number in [500, 20000] Hz, got {physics_rate!r}")
        self.scenario = scenario if isinstance(scenario, Scenario) else load_scenario(scenario)
        self.physics_rate = float(physics_rate)
        self.dt = 1.0 / self.physics_rate
        self.time = 0.0
        c = self.connect(gui)
        p.resetSimulation(physicsClientId=c)
        p.setGravity(0.0, 0.0, -9.81, physicsClientId=c)
        p.setTimeStep(self.dt, physicsClientId=c)
        urdf_path = Path(urdf) if urdf else paths.robot_description("escher.urdf")
        self.body = body = RobotBody(c, urdf_path)
        self.robot, self.joint_names, self.n_joints = body.robot, body.joint_names, body.n_joints
        self.position_limits, self.effort_limits, self.mass = body.position_limits, body.effort_limits, body.mass
        self.check_efforts = EffortCheck(self.joint_names)
        self.ground = self._make_ground()
        self.box = self._make_box() if self.scenario.box is not None else None
        # Torque control: disable the default velocity motors (zero force) once.
        p.setJointMotorControlArray(self.robot, body.revolute, p.VELOCITY_CONTROL,
                                    forces=[0.0] * self.n_joints, physicsClientId=c)
        for link in [-1] + list(range(p.getNumJoints(self.robot, physicsClientId=c))):
            p.changeDynamics(self.robot, link, linearDamping=0.0, angularDamping=0.0,
                             lateralFriction=1.0, physicsClientId=c)
        noise = self.scenario.noise
        self.rng = np.random.default_rng(noise.seed)
        self._ft = {s: AnkleForceTorque(c, self.robot, body.link_index(ANKLE_FT_FRAMES[foot(s)]), self.rng,
                                        noise.ft_force_std, noise.ft_torque_std) for s in SIDES}
        body.sensor_joints = [self._ft[s].joint_index for s in SIDES]
        self._imu = PelvisImu(self._imu_offset(), self.rng, noise.imu_accel_std, noise.imu_gyro_std,
                              noise.imu_accel_bias, noise.imu_gyro_bias)
        self._palm_contacts = self._make_palm_contacts(solver_iterations)
        self.disturbances = Disturbances(body, self.dt)
        model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
        self.hold = JointHold(model, self.joint_names,
                              postures.posture_vector(self.scenario.hold_posture, self.joint_names),
                              self.effort_limits, self.dt)
        self._truth = GroundTruthReader(body, self.box, self._palm_contacts, model)
        self._tau = np.zeros(self.n_joints)
        self.reset(self.scenario.initial_posture)

    # ------------------------------------------------------------------ setup
    def _make_ground(self) -> int:
        c = self.client
        ground = p.createMultiBody(0.0, p.createCollisionShape(p.GEOM_PLANE, physicsClientId=c),
                                   physicsClientId=c)
        p.changeDynamics(ground, -1, lateralFriction=self.scenario.foot_ground_mu,
                         restitution=0.0, physicsClientId=c)
        return ground

    def _make_box(self) -> int:
        """The static box of the scenario (thesis 5.4.1), friction mu_s on its top."""
        c, b = self.client, self.scenario.box
        half = [s / 2.0 for s in b.size]
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=c)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=[0.7, 0.55, 0.35, 1],
                                  physicsClientId=c)
        box = p.createMultiBody(0.0, col, vis, basePosition=b.position,
                                baseOrientation=p.getQuaternionFromEuler([0, 0, b.yaw]),
                                physicsClientId=c)
        p.changeDynamics(box, -1, lateralFriction=b.mu_s, restitution=0.0, physicsClientId=c)
        return box

    def _imu_offset(self) -> np.ndarray:
        """The IMU position in the pelvis link frame, from the loaded (any) configuration."""
        base_q, _ = self.body.base_link_state()
        imu_pos, imu_R = self.body.frame_pose(IMU_FRAME)
        R_base = quat_to_matrix(base_q[3:7])
        if not np.allclose(imu_R, R_base, atol=1e-9):
            raise ValueError(f"{IMU_FRAME} must be parallel to the {BASE_FRAME} frame (zero rpy in the URDF)")
        return R_base.T @ (imu_pos - base_q[:3])

    def _make_palm_contacts(self, solver_iterations: int | None) -> dict:
        """Stick-slip friction (stick_slip.py) of each palm pad on the box, by side."""
        if self.box is None:
            return {}
        b = self.scenario.box
        extra = {} if solver_iterations is None else {"num_solver_iterations": int(solver_iterations)}
        return {s: StickSlipContact(self.client, self.robot, self.body.link_index(HAND_LINKS[hand(s)]),
                                    self.box, -1, mu_s=b.mu_s, mu_k=b.mu_k, **extra) for s in SIDES}

    # ------------------------------------------------------------------ lookups
    def link_index(self, name: str) -> int:
        """PyBullet link index of a URDF link name or fixed-joint frame name (-1 = pelvis)."""
        return self.body.link_index(name)

    def frame_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """World position (m) and rotation matrix of a URDF link frame or fixed frame (l_sole ...)."""
        return self.body.frame_pose(name)

    # ------------------------------------------------------------------ state
    def state(self) -> SimState:
        """q, v (Pinocchio convention, module docstring), efforts applied last step, time."""
        q, v = self.body.pinocchio_state()
        return SimState(q, v, self._tau.copy(), self.time)

    def reset(self, posture: str | Mapping[str, float] = "nominal_stance",
              base_xy: Sequence[float] | None = None, base_yaw: float | None = None) -> None:
        """Teleport the robot to `posture`, at rest, soles on the ground at the scenario base pose."""
        body = self.body
        xy = self.scenario.base_xy if base_xy is None else base_xy
        yaw = self.scenario.base_yaw if base_yaw is None else base_yaw
        body.reset_joints(postures.posture_vector(posture, self.joint_names))
        quat = p.getQuaternionFromEuler([0.0, 0.0, float(yaw)])
        body.set_base_link_pose([xy[0], xy[1], 1.0], quat)
        sole_z = min(body.frame_pose(CONTACT_FRAMES[f])[0][2] for f in FEET)
        body.set_base_link_pose([xy[0], xy[1], 1.0 - sole_z], quat)
        p.resetBaseVelocity(self.robot, [0, 0, 0], [0, 0, 0], physicsClientId=self.client)
        body.invalidate()
        self._tau = np.zeros(self.n_joints)
        self.disturbances.clear()
        self._imu.reset()
        self._update_imu()

    # ------------------------------------------------------------------ stepping
    def step(self, efforts) -> None:
        """Apply `efforts` (N*m, clamped to the URDF effort limits) for one physics step of dt s.

        A malformed command raises ValueError (efforts.py says what is accepted) before anything
        changes.
        """
        tau = np.clip(self.check_efforts(efforts), -self.effort_limits, self.effort_limits)
        c = self.client
        p.setJointMotorControlArray(self.robot, self.body.revolute, p.TORQUE_CONTROL, forces=tau.tolist(),
                                    physicsClientId=c)
        self.disturbances.apply()
        for contact in self._palm_contacts.values():
            contact.update()
        p.stepSimulation(physicsClientId=c)
        self.body.invalidate()
        self._tau = tau
        self.time += self.dt
        self._update_imu()

    def _update_imu(self) -> None:
        base_q, base_v = self.body.base_link_state()
        self._imu.update(quat_to_matrix(base_q[3:7]), base_q[3:7], base_v[:3], base_v[3:], self.dt)

    def joint_hold_efforts(self, target: str | Mapping[str, float] | np.ndarray | None = None,
                           feedforward: np.ndarray | None = None) -> np.ndarray:
        """Joint PD to the hold posture (stand-prep, joint_hold.py), N*m, clamped.

        target: None (the scenario's hold_posture, `hold.target`), a posture name or name->angle
        dict (escher_core.model.postures), or 38 angles in joint_names order (rad); feedforward:
        38 efforts (N*m) added (the hold of a controller that went away)."""
        if target is None:
            q_ref = None
        elif isinstance(target, (Mapping, str)):
            q_ref = postures.posture_vector(target, self.joint_names)
        else:
            q_ref = np.asarray(target, dtype=float)
            if q_ref.shape != (self.n_joints,) or not np.all(np.isfinite(q_ref)):
                raise ValueError(f"hold target: expected {self.n_joints} finite joint angles, "
                                 f"got shape {q_ref.shape}")
        q, qd, _ = self.body.joint_states()
        return self.hold.efforts(q, qd, q_ref, feedforward)

    def joint_positions(self) -> np.ndarray:
        """(38,) rad, the joints' true angles (what the hardware's own joint PD runs on)."""
        return np.array(self.body.joint_states()[0], dtype=float)

    # ------------------------------------------------------------------ disturbances
    def apply_wrench(self, link: str, force, torque=(0.0, 0.0, 0.0), duration: float = 0.0) -> None:
        """Push `link` (a link or frame name) with a world-frame force (N) at its frame origin and
        a world-frame torque (N*m) for `duration` s (at least one step), like Gazebo's
        apply_body_wrench. PushRefused (a ValueError with its PushCode, disturbances.py) for an
        unknown link or a non-finite / wrong-shaped vector.
        """
        self.disturbances.push(link, force, torque, duration)

    # ------------------------------------------------------------------ sensors
    def move_box(self, offset) -> None:
        """Move the box by `offset` (m, world x y z) at once (a fault: the surface moved under the hand)."""
        if self.box is None:
            raise ValueError(f"scenario '{self.scenario.name}' has no box to move")
        pos, orn = p.getBasePositionAndOrientation(self.box, physicsClientId=self.client)
        p.resetBasePositionAndOrientation(self.box, np.add(pos, offset).tolist(), orn, physicsClientId=self.client)

    def remove_box(self) -> None:
        """Take the box out of the world (moved 100 m below the ground: a static body touches nothing there)."""
        self.move_box((0.0, 0.0, -100.0))

    def ankle_wrench(self, side: str, noisy: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """(force N, torque N*m) of the {l,r}_ankle_ft sensor: the wrench the foot exerts on the
        leg, sensor frame, about its origin (sensors.py). side: "left" or "right"."""
        reaction = self.body.joint_states()[2][SIDES.index(check_side(side))]
        return self._ft[side].read(noisy, reaction)

    def imu(self, noisy: bool = True) -> ImuReading:
        """Pelvis IMU: specific force (+9.81 up at rest), angular rate, orientation (sensors.py)."""
        return self._imu.read(noisy)

    def ground_truth(self) -> GroundTruth:
        """True palm contact wrenches/slip (ground_truth.py) by side, and the CoM.

        For tests and plots only: no estimator may use it.
        """
        return self._truth.read(self.time)

"""PyBullet world of the three-link scenario: the arm on its base force-torque sensor, a vertical
wall (a non-gravity-normal surface) and stick-slip friction between the end effector and the wall.

The base sensor: the arm's base is held to the world by a fixed constraint and the sensor reading is
that constraint's force, the force the mount exerts on the base. PyBullet's joint force-torque sensor
(`enableJointForceTorqueSensor` on a fixed joint of a fixed-base btMultiBody) is exact at rest but
wrong while the arm moves (bullet3 issues #4451, #2966; measured here on this arm swinging freely from
rest: 1% off Newton's law after 0.04 s, 30% after 0.12 s), so it cannot see the momentum of a sliding arm. The constraint force comes from the
same solver pass as the contact and matches Newton's law for the arm to the solver's precision.
"""
from __future__ import annotations

import math

import numpy as np
import pybullet as p

from escher_core.paths import robot_description
from escher_core.sim.client import PhysicsClient
from escher_core.sim.stick_slip import StickSlipContact
from escher_core.three_link.arm_model import GRAVITY, JOINT_NAMES, LINK_LENGTH, TIP_RADIUS

CONTACT_SLOP = 1e-5  # m, Bullet's default contactSlop
WALL_X = 0.95       # m, the wall's face is the plane x = WALL_X; its normal into the arm is -x
TIP_HEIGHT = 0.45   # m, initial height of the end effector on the wall
# contact frame on the wall (architecture convention: z = normal, force of the surface on the robot)
WALL_NORMAL = np.array([-1.0, 0.0, 0.0])    # from the wall into the arm
WALL_TANGENT = np.array([0.0, 0.0, 1.0])    # direction of the applied tangential force (up)


def initial_configuration(wall_x: float = WALL_X, tip_height: float = TIP_HEIGHT) -> np.ndarray:
    """Joint angles (rad) with the sphere touching the wall at tip_height, link 3 horizontal
    (along the wall normal), elbow up. A joint angle q about +y turns a link's +x towards -z."""
    wrist = np.array([wall_x - TIP_RADIUS - LINK_LENGTH, tip_height - 0.02])  # joint_1 at z=0.02
    d = float(np.linalg.norm(wrist))
    if not 0.0 < d < 2 * LINK_LENGTH:
        raise ValueError(f"wall_x={wall_x}, tip_height={tip_height} is out of the arm's reach")
    elbow = math.acos((d * d - 2 * LINK_LENGTH ** 2) / (2 * LINK_LENGTH ** 2))
    phi1 = math.atan2(wrist[1], wrist[0]) + math.atan2(LINK_LENGTH * math.sin(elbow),
                                                       LINK_LENGTH * (1 + math.cos(elbow)))
    phi2 = phi1 - elbow          # link angles above the horizontal
    return np.array([-phi1, -(phi2 - phi1), phi2])


class ThreeLinkWorld(PhysicsClient):
    """The simulated hardware: `step(tau)` one physics tick with joint torques (N*m); sensors
    `joint_state()`, `base_force()`; `ground_truth()` for tests and plots only."""

    def __init__(self, mu_s: float, mu_k: float, physics_rate: float = 1000.0,
                 wall_x: float = WALL_X, tip_height: float = TIP_HEIGHT) -> None:
        if not (math.isfinite(physics_rate) and physics_rate > 0):
            raise ValueError(f"physics_rate must be > 0 Hz, got {physics_rate!r}")
        self.dt = 1.0 / physics_rate
        c = self.connect()
        try:
            p.setGravity(*GRAVITY, physicsClientId=c)
            p.setTimeStep(self.dt, physicsClientId=c)
            self.arm = p.loadURDF(str(robot_description("three_link.urdf")), useFixedBase=False,
                                  flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=c)
            self.mount = p.createConstraint(self.arm, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0],
                                            [0, 0, 0], [0, 0, 0], physicsClientId=c)
            p.changeConstraint(self.mount, maxForce=1e9, physicsClientId=c)
            names = {p.getJointInfo(self.arm, j, physicsClientId=c)[1].decode(): j
                     for j in range(p.getNumJoints(self.arm, physicsClientId=c))}
            self.joints = [names[n] for n in JOINT_NAMES]
            self.tip_link = names["tip"]
            self.link_3 = names["joint_3"]      # PyBullet link index = index of its parent joint
            for link in range(-1, p.getNumJoints(self.arm, physicsClientId=c)):
                p.changeDynamics(self.arm, link, linearDamping=0.0, angularDamping=0.0,
                                 jointDamping=0.0, physicsClientId=c)
            self.wall_x = float(wall_x)
            shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=[0.05, 0.5, 1.5],
                                           physicsClientId=c)
            # Bullet pushes a contact back only once it penetrates deeper than its contact slop
            # (1e-5 m) and then holds it there; the sphere starts at that depth, so the normal
            # force builds up from the first tick (no coasting into the wall, no impact)
            self.wall = p.createMultiBody(0.0, shape,
                                          basePosition=[wall_x - CONTACT_SLOP + 0.05, 0.0, 0.5],
                                          physicsClientId=c)
            p.changeDynamics(self.wall, -1, lateralFriction=1.0, physicsClientId=c)
            self.q_initial = initial_configuration(wall_x, tip_height)
            for j, qj in zip(self.joints, self.q_initial):
                p.resetJointState(self.arm, j, qj, physicsClientId=c)
            # torque control: PyBullet's default velocity motors off first
            p.setJointMotorControlArray(self.arm, self.joints, p.VELOCITY_CONTROL,
                                        forces=[0.0] * 3, physicsClientId=c)
            self.contact = StickSlipContact(c, self.arm, self.link_3, self.wall, -1, mu_s, mu_k)
        except Exception:
            self.close()
            raise
        self.steps = 0

    @property
    def time(self) -> float:
        return self.steps * self.dt

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Joint angles (rad) and rates (rad/s), the encoders."""
        s = p.getJointStates(self.arm, self.joints, physicsClientId=self.client)
        return np.array([x[0] for x in s]), np.array([x[1] for x in s])

    def base_force(self) -> np.ndarray:
        """The base force-torque sensor's force (N, world = sensor frame): the force the mount
        exerts on the robot's base over the last tick."""
        return np.array(p.getConstraintState(self.mount, physicsClientId=self.client)[:3])

    def step(self, tau) -> None:
        """One physics tick with joint torques tau (N*m)."""
        tau = np.asarray(tau, float)
        if tau.shape != (3,) or not np.all(np.isfinite(tau)):
            raise ValueError(f"tau must be 3 finite joint torques, got {tau!r}")
        p.setJointMotorControlArray(self.arm, self.joints, p.TORQUE_CONTROL, forces=tau.tolist(),
                                    physicsClientId=self.client)
        p.stepSimulation(physicsClientId=self.client)
        self.contact.update()       # stick/slip for the next tick (the module's "before each step")
        self.steps += 1

    def ground_truth(self) -> dict:
        """True contact state after the last tick (tests and plots only; never for estimation):
        force the end effector applies to the wall (N, world), its normal/tangential parts, sliding,
        slip velocity (m/s, world), tip position (m)."""
        f_e = -self.contact.force_on_a
        return {"force": f_e, "f_n": float(f_e @ -WALL_NORMAL), "f_t": float(f_e @ WALL_TANGENT),
                "sliding": self.contact.sliding, "slip_velocity": self.contact.slip_velocity.copy(),
                "in_contact": self.contact.in_contact,
                "tip": np.array(p.getLinkState(self.arm, self.tip_link,
                                               physicsClientId=self.client)[4])}

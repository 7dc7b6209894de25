"""EscherWorld: the ESCHER humanoid in PyBullet, torque controlled, with its sensors.

    world = EscherWorld("box")                      # config/scenario_box.yaml, DIRECT, 1 kHz
    for _ in range(1000):
        world.step(world.joint_hold_efforts())     # stand-prep joint hold
    q, v, tau = world.state()                       # Pinocchio convention
    f, t = world.ankle_wrench("left")               # sensors.py for the conventions
    imu = world.imu()
    gt = world.ground_truth()                       # tests and plots only

State convention (Pinocchio free-flyer, the `pelvis` LINK frame, not PyBullet's inertial frame):
q = [p_world (3), quat x y z w (4), joint angles (38)], v = [R^T v_world (3), R^T omega_world (3),
joint rates (38)], joints in `joint_names` order (URDF order, the same as Pinocchio's).
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as p

from escher_core import paths
from escher_core.model import postures
from escher_core.sim.scenario import Scenario, load_scenario
from escher_core.sim.sensors import AnkleForceTorque, ImuReading, PelvisImu, cross, quat_to_matrix

SIDES = {"left": "l", "right": "r", "l": "l", "r": "r"}

# Joint-hold PD gains (N*m/rad, N*m*s/rad) by joint-name part. The legs must be stiff: the
# standing robot is an inverted pendulum (m g h = 755 N*m/rad) on hip, knee and ankle in series.
# Damping is bounded by the explicit PD at 1 kHz on the light feet (ankle Kd 150 goes unstable).
_HOLD_GAINS = {
    "hip_yaw": (2000.0, 40.0), "hip_roll": (5000.0, 100.0), "hip_pitch": (5000.0, 100.0),
    "knee": (5000.0, 100.0), "ankle_pitch": (5000.0, 50.0), "ankle_roll": (5000.0, 50.0),
    "torso": (2500.0, 50.0), "neck": (40.0, 2.0), "lidar_roll": (5.0, 0.1),
    "shoulder": (150.0, 3.0), "elbow": (100.0, 2.0), "wrist": (30.0, 0.3),
    "finger": (2.0, 0.01), "thumb": (2.0, 0.01),
}


def _hold_gain(name: str) -> tuple[float, float]:
    for key, g in _HOLD_GAINS.items():
        if key in name:
            return g
    raise KeyError(name)


@dataclass(frozen=True)
class SimState:
    q: np.ndarray  # (45,) Pinocchio configuration
    v: np.ndarray  # (44,) Pinocchio velocity
    tau: np.ndarray  # (38,) joint efforts applied in the last step, N*m
    time: float  # s


@dataclass(frozen=True)
class PalmTruth:
    in_contact: bool
    force: np.ndarray  # (3,) N, palm frame: force the box exerts on the hand (F_N = +f_z)
    torque: np.ndarray  # (3,) N*m, palm frame, about the palm frame origin
    slip_velocity: np.ndarray  # (3,) m/s, palm frame: palm velocity relative to the box, tangential
    sliding: bool


@dataclass(frozen=True)
class GroundTruth:
    time: float
    palms: dict  # "left"/"right" -> PalmTruth
    com: np.ndarray  # (3,) m, world
    com_velocity: np.ndarray  # (3,) m/s, world


class EscherWorld:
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
        self._base_cache = None
        self._joint_cache = None
        self.client = p.connect(p.GUI if gui else p.DIRECT)
        c = self.client
        p.resetSimulation(physicsClientId=c)
        p.setGravity(0.0, 0.0, -9.81, physicsClientId=c)
        p.setTimeStep(self.dt, physicsClientId=c)
        urdf_path = Path(urdf) if urdf else paths.robot_description("escher.urdf")
        self.robot = p.loadURDF(str(urdf_path), [0, 0, 1.0], flags=p.URDF_USE_INERTIA_FROM_FILE,
                                physicsClientId=c)
        self._map_joints()
        self._make_ground()
        self.box = self._make_box() if self.scenario.box is not None else None
        # Torque control: disable the default velocity motors (zero force) once.
        p.setJointMotorControlArray(self.robot, self._rev, p.VELOCITY_CONTROL,
                                    forces=[0.0] * self.n_joints, physicsClientId=c)
        for link in [-1] + list(range(p.getNumJoints(self.robot, physicsClientId=c))):
            p.changeDynamics(self.robot, link, linearDamping=0.0, angularDamping=0.0,
                             lateralFriction=1.0, physicsClientId=c)
        noise = self.scenario.noise
        self.rng = np.random.default_rng(noise.seed)
        self._ft = {s: AnkleForceTorque(c, self.robot, self._fixed[f"{s}_ankle_ft"], self.rng,
                                        noise.ft_force_std, noise.ft_torque_std) for s in "lr"}
        # IMU position in the pelvis link frame, from the loaded (any) configuration.
        base_q, _ = self._base_link_state()
        imu_pos, imu_R = self.frame_pose("pelvis_imu")
        R_base = quat_to_matrix(base_q[3:7])
        if not np.allclose(imu_R, R_base, atol=1e-9):
            raise ValueError("pelvis_imu must be parallel to the pelvis frame (zero rpy in the URDF)")
        imu_offset = R_base.T @ (imu_pos - base_q[:3])
        self._ft_joints = [self._fixed["l_ankle_ft"], self._fixed["r_ankle_ft"]]
        self._imu = PelvisImu(imu_offset, self.rng, noise.imu_accel_std, noise.imu_gyro_std,
                              noise.imu_accel_bias, noise.imu_gyro_bias)
        self._palm_contacts = self._make_palm_contacts(solver_iterations)
        self._wrenches: list[list] = []  # [link index, force, torque, steps left]
        self._tau = np.zeros(self.n_joints)
        self.hold_target = postures.posture_vector(self.scenario.hold_posture, self.joint_names)
        self.hold_kp, self.hold_kd = self._hold_gains(urdf_path)
        self.reset(self.scenario.initial_posture)

    # ------------------------------------------------------------------ setup
    def _map_joints(self) -> None:
        c = self.client
        self._rev: list[int] = []
        self._fixed: dict[str, int] = {}
        self._link: dict[str, int] = {p.getBodyInfo(self.robot, physicsClientId=c)[0].decode(): -1}
        names, lo, hi, eff, vel = [], [], [], [], []
        for j in range(p.getNumJoints(self.robot, physicsClientId=c)):
            info = p.getJointInfo(self.robot, j, physicsClientId=c)
            name = info[1].decode()
            self._link[info[12].decode()] = j
            if info[2] == p.JOINT_REVOLUTE:
                self._rev.append(j)
                names.append(name)
                lo.append(info[8]); hi.append(info[9]); eff.append(info[10]); vel.append(info[11])
            elif info[2] == p.JOINT_FIXED:
                self._fixed[name] = j
            else:
                raise ValueError(f"unexpected joint type {info[2]} of {name!r} in the URDF")
        self.joint_names: tuple[str, ...] = tuple(names)
        self.n_joints = len(names)
        self.position_limits = (np.array(lo), np.array(hi))  # rad
        self.effort_limits = np.array(eff)  # N*m
        self.velocity_limits = np.array(vel)  # rad/s
        self._index = {n: i for i, n in enumerate(names)}
        dyn = p.getDynamicsInfo(self.robot, -1, physicsClientId=c)
        self._base_com_local = np.asarray(dyn[3])  # inertial frame origin in the pelvis frame
        self._base_com_rot = quat_to_matrix(dyn[4])
        self._com_rot_identity = bool(np.allclose(self._base_com_rot, np.eye(3)))
        masses = [dyn[0]] + [p.getDynamicsInfo(self.robot, j, physicsClientId=c)[0]
                             for j in range(p.getNumJoints(self.robot, physicsClientId=c))]
        self._link_masses = np.array(masses)
        self.mass = float(self._link_masses.sum())  # kg

    def _make_ground(self) -> None:
        c = self.client
        shape = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=c)
        self.ground = p.createMultiBody(0.0, shape, physicsClientId=c)
        p.changeDynamics(self.ground, -1, lateralFriction=self.scenario.foot_ground_mu,
                         restitution=0.0, physicsClientId=c)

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

    def _make_palm_contacts(self, solver_iterations: int | None) -> dict:
        """Stick-slip friction for each palm pad on the box (stick_slip.py when available)."""
        if self.box is None:
            return {}
        try:
            from escher_core.sim.stick_slip import StickSlipContact
        except ImportError:  # the module is written by another engineer; plain friction until then
            return {}
        b = self.scenario.box
        extra = {} if solver_iterations is None else {"num_solver_iterations": int(solver_iterations)}
        return {s: StickSlipContact(self.client, self.robot, self._link[f"{s}_hand"], self.box, -1,
                                    mu_s=b.mu_s, mu_k=b.mu_k, **extra) for s in "lr"}

    def _hold_gains(self, urdf_path: Path) -> tuple[np.ndarray, np.ndarray]:
        """Joint-hold gains: the table above, capped for the light upper-body joints so the explicit
        PD stays stable at this time step: Kd <= 0.3 M_ii / dt, Kp <= 0.05 M_ii / dt^2 (M_ii: the
        joint's diagonal of the joint-space inertia in the hold posture, from Pinocchio).
        The leg joints are not capped by M_ii: standing, their load is the whole body above the foot."""
        import pinocchio as pin

        gains = np.array([_hold_gain(n) for n in self.joint_names])
        model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
        self._pin_model, self._pin_data = model, model.createData()
        q = pin.neutral(model)
        q[7:] = self.hold_target  # same joint order (tests/test_description.py)
        M = pin.crba(model, model.createData(), q)
        m_ii = np.diag(M)[6:]
        legs = np.array([any(k in n for k in ("hip", "knee", "ankle")) for n in self.joint_names])
        # the leg gains are tuned at 1 kHz; at a slower rate soften them (measured: standing at
        # 500 Hz needs Kd scaled with the rate; 500-4000 Hz checked)
        slow = min(1.0, 1e-3 / self.dt)
        kp = np.where(legs, gains[:, 0] * np.sqrt(slow), np.minimum(gains[:, 0], 0.05 * m_ii / self.dt**2))
        kd = np.where(legs, gains[:, 1] * slow, np.minimum(gains[:, 1], 0.3 * m_ii / self.dt))
        return kp, kd

    # ------------------------------------------------------------------ lookups
    def joint_index(self, name: str) -> int:
        """Index of a revolute joint in `joint_names`; ValueError names the unknown joint."""
        try:
            return self._index[name]
        except KeyError:
            raise ValueError(f"unknown joint {name!r}; joints: {list(self.joint_names)}") from None

    def link_index(self, name: str) -> int:
        """PyBullet link index of a URDF link name or fixed-joint frame name (-1 = pelvis)."""
        if name in self._fixed:
            return self._fixed[name]
        if name in self._link:
            return self._link[name]
        raise ValueError(f"unknown link or frame {name!r}; links: {sorted(self._link)}, "
                         f"frames: {sorted(self._fixed)}")

    def frame_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """World position (m) and rotation matrix of a URDF link frame or fixed frame (l_sole ...)."""
        j = self.link_index(name)
        if j == -1:
            q, _ = self._base_link_state()
            return q[:3].copy(), quat_to_matrix(q[3:7])
        ls = p.getLinkState(self.robot, j, computeForwardKinematics=1, physicsClientId=self.client)
        return np.asarray(ls[4]), quat_to_matrix(ls[5])

    # ------------------------------------------------------------------ state
    def _base_link_state(self) -> tuple[np.ndarray, np.ndarray]:
        """([pos, quat] of the pelvis link frame, [v_world, omega_world] of its origin).

        Cached until the next step / reset (callers must not modify the arrays)."""
        if self._base_cache is None:
            self._base_cache = self._read_base_link_state()
        return self._base_cache

    def _read_base_link_state(self) -> tuple[np.ndarray, np.ndarray]:
        c = self.client
        pos_com, quat_com = p.getBasePositionAndOrientation(self.robot, physicsClientId=c)
        v_com, omega = p.getBaseVelocity(self.robot, physicsClientId=c)
        R_com = quat_to_matrix(quat_com)
        R = R_com @ self._base_com_rot.T
        r = R @ self._base_com_local  # link origin -> inertial origin, world
        pos = np.asarray(pos_com) - r
        omega = np.asarray(omega)
        v = np.asarray(v_com) - cross(omega, r)
        quat = np.asarray(quat_com) if self._com_rot_identity else _matrix_to_quat(R)
        return np.concatenate([pos, quat]), np.concatenate([v, omega])

    def state(self) -> SimState:
        """q, v (Pinocchio convention, module docstring), efforts applied last step, time."""
        base_q, base_v = self._base_link_state()
        qj, vj, _ = self._joint_states()
        R = quat_to_matrix(base_q[3:7])
        v = np.concatenate([R.T @ base_v[:3], R.T @ base_v[3:], vj])
        return SimState(np.concatenate([base_q, qj]), v, self._tau.copy(), self.time)

    def reset(self, posture: str | Mapping[str, float] = "nominal_stance",
              base_xy: Sequence[float] | None = None, base_yaw: float | None = None) -> None:
        """Teleport the robot to `posture`, at rest, soles on the ground at the scenario base pose."""
        c = self.client
        qj = postures.posture_vector(posture, self.joint_names)
        xy = self.scenario.base_xy if base_xy is None else base_xy
        yaw = self.scenario.base_yaw if base_yaw is None else base_yaw
        for j, a in zip(self._rev, qj):
            p.resetJointState(self.robot, j, float(a), 0.0, physicsClientId=c)
        quat = p.getQuaternionFromEuler([0.0, 0.0, float(yaw)])
        self._set_base_link_pose([xy[0], xy[1], 1.0], quat)
        sole_z = min(self.frame_pose(f"{s}_sole")[0][2] for s in "lr")
        self._set_base_link_pose([xy[0], xy[1], 1.0 - sole_z], quat)
        p.resetBaseVelocity(self.robot, [0, 0, 0], [0, 0, 0], physicsClientId=c)
        self._invalidate()
        self._tau = np.zeros(self.n_joints)
        self._wrenches.clear()
        self._imu.reset()
        self._update_imu()

    def _invalidate(self) -> None:
        """Forget the per-tick caches of base and joint states (after any change of the physics)."""
        self._base_cache = None
        self._joint_cache = None

    def _joint_states(self) -> tuple[np.ndarray, np.ndarray, list]:
        """(q, qdot) of the 38 joints and the ankle F/T reactions [left, right], cached per tick."""
        if self._joint_cache is None:
            js = p.getJointStates(self.robot, self._rev + self._ft_joints, physicsClientId=self.client)
            n = self.n_joints
            q = np.fromiter((s[0] for s in js[:n]), float, n)
            qd = np.fromiter((s[1] for s in js[:n]), float, n)
            self._joint_cache = (q, qd, [js[n][2], js[n + 1][2]])
        return self._joint_cache

    def _set_base_link_pose(self, pos, quat) -> None:
        """Place the pelvis LINK frame (PyBullet's reset takes the inertial frame)."""
        R = quat_to_matrix(quat)
        com = np.asarray(pos) + R @ self._base_com_local
        q_com = _matrix_to_quat(R @ self._base_com_rot)
        p.resetBasePositionAndOrientation(self.robot, com.tolist(), q_com.tolist(),
                                          physicsClientId=self.client)
        self._invalidate()

    # ------------------------------------------------------------------ stepping
    def validate_efforts(self, efforts) -> np.ndarray:
        """The efforts as a float array of length 38; ValueError naming the problem otherwise.

        Accepts a sequence in `joint_names` order or a mapping joint name -> effort (N*m) that
        names every joint exactly once.
        """
        if isinstance(efforts, Mapping):
            unknown = sorted(set(efforts) - set(self.joint_names))
            missing = [n for n in self.joint_names if n not in efforts]
            if unknown or missing:
                raise ValueError(f"effort command: unknown joints {unknown}, missing joints {missing}")
            efforts = [efforts[n] for n in self.joint_names]
        try:
            tau = np.asarray(efforts, dtype=float)
        except (TypeError, ValueError) as e:
            raise ValueError(f"effort command: not numbers ({e})") from None
        if tau.shape != (self.n_joints,):
            raise ValueError(f"effort command: expected {self.n_joints} efforts "
                             f"(one per joint in joint_names order), got shape {tau.shape}")
        bad = [self.joint_names[i] for i in np.flatnonzero(~np.isfinite(tau))]
        if bad:
            raise ValueError(f"effort command: non-finite effort for joints {bad}")
        return tau

    def step(self, efforts) -> None:
        """Apply `efforts` (N*m, clamped to the URDF effort limits) for one physics step of dt s.

        A malformed command raises ValueError (see validate_efforts) before anything changes.
        """
        tau = np.clip(self.validate_efforts(efforts), -self.effort_limits, self.effort_limits)
        c = self.client
        p.setJointMotorControlArray(self.robot, self._rev, p.TORQUE_CONTROL, forces=tau.tolist(),
                                    physicsClientId=c)
        self._apply_wrenches()
        for contact in self._palm_contacts.values():
            contact.update()
        p.stepSimulation(physicsClientId=c)
        self._invalidate()
        self._tau = tau
        self.time += self.dt
        self._update_imu()

    def _update_imu(self) -> None:
        base_q, base_v = self._base_link_state()
        self._imu.update(quat_to_matrix(base_q[3:7]), base_q[3:7], base_v[:3], base_v[3:], self.dt)

    def joint_hold_efforts(self, target: str | Mapping[str, float] | np.ndarray | None = None
                           ) -> np.ndarray:
        """Joint PD to the hold posture (stand-prep), N*m, clamped: tau = Kp (q_ref - q) - Kd qdot.

        target: None (the scenario's hold_posture, `hold_target`), a posture name or name->angle
        dict (posture.py), or 38 angles in joint_names order (rad)."""
        if target is None:
            q_ref = self.hold_target
        elif isinstance(target, (Mapping, str)):
            q_ref = postures.posture_vector(target, self.joint_names)
        else:
            q_ref = np.asarray(target, dtype=float)
            if q_ref.shape != (self.n_joints,) or not np.all(np.isfinite(q_ref)):
                raise ValueError(f"hold target: expected {self.n_joints} finite joint angles, "
                                 f"got shape {q_ref.shape}")
        q, qd, _ = self._joint_states()
        tau = self.hold_kp * (q_ref - q) - self.hold_kd * qd
        return np.clip(tau, -self.effort_limits, self.effort_limits)

    # ------------------------------------------------------------------ disturbances
    def apply_wrench(self, link: str, force, torque=(0.0, 0.0, 0.0), duration: float = 0.0) -> None:
        """Push `link` (a link or frame name) with a world-frame force (N) at its frame origin and
        a world-frame torque (N*m) for `duration` s (at least one step), like Gazebo's
        apply_body_wrench. ValueError for an unknown link or a non-finite / wrong-shaped vector.
        """
        j = self.link_index(link)
        f = np.asarray(force, dtype=float)
        t = np.asarray(torque, dtype=float)
        if f.shape != (3,) or t.shape != (3,) or not (np.all(np.isfinite(f)) and np.all(np.isfinite(t))):
            raise ValueError(f"apply_wrench: force and torque must be 3 finite numbers each, "
                             f"got {force!r}, {torque!r}")
        if not (np.isfinite(duration) and duration >= 0):
            raise ValueError(f"apply_wrench: duration must be >= 0 s, got {duration!r}")
        self._wrenches.append([j, f, t, max(1, int(round(duration / self.dt)))])

    def _apply_wrenches(self) -> None:
        c = self.client
        for w in self._wrenches:
            j, f, t, _ = w
            pos = self._frame_origin(j)
            p.applyExternalForce(self.robot, j, f.tolist(), pos.tolist(), p.WORLD_FRAME,
                                 physicsClientId=c)
            if np.any(t):
                p.applyExternalTorque(self.robot, j, t.tolist(), p.WORLD_FRAME, physicsClientId=c)
            w[3] -= 1
        self._wrenches = [w for w in self._wrenches if w[3] > 0]

    def _frame_origin(self, j: int) -> np.ndarray:
        if j == -1:
            return self._base_link_state()[0][:3].copy()
        return np.asarray(p.getLinkState(self.robot, j, computeForwardKinematics=1,
                                         physicsClientId=self.client)[4])

    # ------------------------------------------------------------------ sensors
    def ankle_wrench(self, side: str, noisy: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """(force N, torque N*m) of the {l,r}_ankle_ft sensor: the wrench the foot exerts on the
        leg, sensor frame, about its origin (sensors.py). side: "left"/"right" (or "l"/"r")."""
        if side not in SIDES:
            raise ValueError(f"side must be one of {sorted(SIDES)}, got {side!r}")
        s = SIDES[side]
        reaction = self._joint_states()[2][0 if s == "l" else 1]
        return self._ft[s].read(noisy, reaction)

    def imu(self, noisy: bool = True) -> ImuReading:
        """Pelvis IMU: specific force (+9.81 up at rest), angular rate, orientation (sensors.py)."""
        return self._imu.read(noisy)

    def ground_truth(self) -> GroundTruth:
        """True palm contact wrenches/slip (from PyBullet contact points with the box) and CoM.

        For tests and plots only: no estimator may use it.
        """
        palms = {"left": self._palm_truth("l"), "right": self._palm_truth("r")}
        com, com_v = self._com()
        return GroundTruth(self.time, palms, com, com_v)

    def _palm_truth(self, s: str) -> PalmTruth:
        c = self.client
        zero = np.zeros(3)
        if self.box is None:
            return PalmTruth(False, zero, zero.copy(), zero.copy(), False)
        o, R = self.frame_pose(f"{s}_palm")
        hand = self._link[f"{s}_hand"]
        # PyBullet reports a contact's lateral friction as the force on the body with the lower
        # unique id (whatever the query order); the normal force acts along contactNormalOnB (B -> A).
        sign = 1.0 if self.robot < self.box else -1.0
        force, torque = np.zeros(3), np.zeros(3)
        pts = p.getContactPoints(self.robot, self.box, hand, -1, physicsClientId=c)
        for pt in pts:
            f = pt[9] * np.asarray(pt[7]) + sign * (pt[10] * np.asarray(pt[11])
                                                    + pt[12] * np.asarray(pt[13]))
            force += f
            torque += cross(np.asarray(pt[6]) - o, f)  # pt[6]: position on B (the box)
        ls = p.getLinkState(self.robot, self._fixed[f"{s}_palm"], computeLinkVelocity=1,
                            physicsClientId=c)
        v = R.T @ np.asarray(ls[6])
        v[2] = 0.0  # tangential part, palm frame (the box is static)
        contact = self._palm_contacts.get(s)
        sliding = bool(contact.sliding) if contact is not None else bool(
            len(pts) > 0 and np.linalg.norm(v) > 1e-3)
        return PalmTruth(len(pts) > 0, R.T @ force, R.T @ torque, v, sliding)

    def _com(self) -> tuple[np.ndarray, np.ndarray]:
        """CoM position and velocity (world), from Pinocchio on the exact simulated state."""
        import pinocchio as pin

        st = self.state()
        pin.centerOfMass(self._pin_model, self._pin_data, st.q, st.v)
        return self._pin_data.com[0].copy(), self._pin_data.vcom[0].copy()

    def close(self) -> None:
        """Disconnect the PyBullet client (the world is unusable afterwards)."""
        if self.client is not None and p.isConnected(self.client):
            p.disconnect(self.client)
        self.client = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _matrix_to_quat(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w) of a rotation matrix."""
    w = np.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2])) / 2.0
    x = np.sqrt(max(0.0, 1.0 + R[0, 0] - R[1, 1] - R[2, 2])) / 2.0
    y = np.sqrt(max(0.0, 1.0 - R[0, 0] + R[1, 1] - R[2, 2])) / 2.0
    z = np.sqrt(max(0.0, 1.0 - R[0, 0] - R[1, 1] + R[2, 2])) / 2.0
    x = np.copysign(x, R[2, 1] - R[1, 2])
    y = np.copysign(y, R[0, 2] - R[2, 0])
    z = np.copysign(z, R[1, 0] - R[0, 1])
    q = np.array([x, y, z, w])
    return q / np.linalg.norm(q)

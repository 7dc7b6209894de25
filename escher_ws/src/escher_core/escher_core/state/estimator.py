"""BaseStateEstimator: the floating base from the IMU, the joint encoders and the ankle F/T.

    est = BaseStateEstimator(initial_xy=(0, 0), initial_yaw=0.0)
    for each sample:
        e = est.step(t, specific_force, rate, joint_positions, ft_normal_forces, contact_set=None)
        if e is not None:   # None until the robot stands still on both feet (the start)
            q[:7], v[:6] = e.q_base, e.v_base          # Pinocchio free-flyer convention

Frames (REP 105): pose of the `pelvis` link in the world, twist of the pelvis origin in the pelvis
frame; covariances of [position, rotation about the world axes] and of [linear, angular] in the
pelvis frame (6x6, SI units). The estimator's world is the scenario's: it starts at the given
pelvis x, y and heading, both soles flat on level ground of the given height (the tilt from the
leg kinematics).
It reads no simulator state: only what the sensors give (escher_core.sim.hardware).
"""
from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from escher_core.gravity import G
from escher_core.model.names import FEET
from escher_core.rotations import cross
from escher_core.state.config import EstimatorConfig
from escher_core.state.contact import FootContactDetector
from escher_core.state.ekf import BG, CORE, P, TH, V, FlatFootEkf
from escher_core.state.leg_kinematics import LegKinematics



@dataclass(frozen=True)
class BaseEstimate:
    time: float                    # s
    position: np.ndarray           # (3,) m, pelvis origin, world
    orientation: np.ndarray        # (4,) quaternion x, y, z, w, pelvis -> world
    linear_velocity: np.ndarray    # (3,) m/s, pelvis origin, pelvis frame
    angular_velocity: np.ndarray   # (3,) rad/s, pelvis frame
    pose_covariance: np.ndarray    # (6, 6) [position m; rotation rad about world axes]
    twist_covariance: np.ndarray   # (6, 6) [linear m/s; angular rad/s], pelvis frame
    contacts: tuple[str, ...]      # the feet used as anchors at this sample

    @property
    def q_base(self) -> np.ndarray:
        """(7,) [position, quaternion x y z w]: the free-flyer part of q."""
        return np.concatenate([self.position, self.orientation])

    @property
    def v_base(self) -> np.ndarray:
        """(6,) [linear, angular] in the pelvis frame: the free-flyer part of v."""
        return np.concatenate([self.linear_velocity, self.angular_velocity])


def _yaw_matrix(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _mean_rotation(rotations) -> np.ndarray:
    """The chordal mean of rotation matrices (their sum projected onto SO(3))."""
    U, _, Vt = np.linalg.svd(np.sum(rotations, axis=0))
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))])
    return U @ D @ Vt


def _quat_xyzw(R: np.ndarray) -> np.ndarray:
    q = pin.Quaternion(R)
    q.normalize()
    return np.array([q.x, q.y, q.z, q.w])


class BaseStateEstimator:
    def __init__(self, config: EstimatorConfig | None = None, kinematics: LegKinematics | None = None,
                 initial_xy: Sequence[float] = (0.0, 0.0), initial_yaw: float = 0.0,
                 ground_height: float = 0.0):
        self.config = config if config is not None else EstimatorConfig.load()
        self.kin = kinematics if kinematics is not None else LegKinematics()
        xy = np.asarray(initial_xy, dtype=float)
        if xy.shape != (2,) or not np.all(np.isfinite(xy)):
            raise ValueError(f"initial_xy must be 2 finite numbers (m), got {initial_xy!r}")
        if not (np.isfinite(initial_yaw) and np.isfinite(ground_height)):
            raise ValueError(f"initial_yaw and ground_height must be finite, got {initial_yaw!r}, {ground_height!r}")
        self.initial_xy, self.initial_yaw, self.ground_height = xy, float(initial_yaw), float(ground_height)
        c = self.config
        self.contact = FootContactDetector(c.contact_on_force, c.contact_off_force)
        self.ekf = FlatFootEkf(FEET)
        self._q_core = np.r_[np.zeros(3), np.full(3, c.accel_noise_density ** 2),
                             np.full(3, c.gyro_noise_density ** 2), np.full(3, c.accel_bias_walk ** 2),
                             np.full(3, c.gyro_bias_walk ** 2)]
        # a stance sole's random walk per world axis [position; rotation]: on both feet as
        # foot_rotation_walk about every axis, alone (single support) its yaw as single_support_yaw_walk
        self._q_foot = np.r_[np.full(3, c.foot_position_walk ** 2), np.full(3, c.foot_rotation_walk ** 2)]
        self._q_foot_alone = self._q_foot.copy()
        self._q_foot_alone[5] = c.single_support_yaw_walk ** 2
        # while the IMU is stale: no acceleration is predicted, and this much of it is allowed
        self._q_stale = self._q_core.copy()
        self._q_stale[3:6] = c.imu_stale_accel_noise_density ** 2
        self.started = False
        self._t: float | None = None
        self._dt = 1e-3          # s, the last sample period (the gyro noise in the twist covariance)
        # the output Jacobians' constant blocks (estimate() fills the others)
        R_bi, o = self.kin.imu_rotation, self.kin.imu_position
        self._Jp = np.zeros((6, CORE))
        self._Jp[0:3, P] = np.eye(3)
        self._Jp[3:6, TH] = np.eye(3)
        self._Jt = np.zeros((6, CORE))
        self._Jt[0:3, BG] = -pin.skew(o) @ R_bi
        self._Jt[3:6, BG] = -R_bi
        G_ = np.vstack([-pin.skew(o) @ R_bi, -R_bi])
        self._GGt = G_ @ G_.T

    # ------------------------------------------------------------------ start
    def _start(self, t: float, soles: dict) -> None:
        """Initial state with both soles flat on level ground of the given height, the pelvis at the
        given x, y and heading: R_imu = Rz(yaw) C_sole^T (the mean of the two soles' tilts), p from
        the soles' height, at rest, biases 0 with their priors' std."""
        c, kin = self.config, self.kin
        R_ground = _yaw_matrix(self.initial_yaw)
        # each sole flat on the ground: the IMU orientation R = Q_sole C^T with Q_sole level
        tilts = [C.T for _, C in soles.values()]
        R_tilt = _mean_rotation(tilts)
        # heading of the pelvis = initial_yaw: R_base = Rz(yaw) * (R_tilt's tilt without its yaw)
        R_base0 = R_tilt @ kin.imu_rotation.T
        yaw0 = np.arctan2(R_base0[1, 0], R_base0[0, 0])
        R_imu = R_ground @ _yaw_matrix(-yaw0) @ R_tilt
        R_base = R_imu @ kin.imu_rotation.T
        p = np.zeros(3)
        p[:2] = self.initial_xy + (R_base @ kin.imu_position)[:2]
        p[2] = self.ground_height - np.mean([(R_imu @ s)[2] for s, _ in soles.values()])
        std = np.r_[np.full(3, c.initial_position_std), np.full(3, c.initial_velocity_std),
                    c.initial_tilt_std, c.initial_tilt_std, c.initial_yaw_std,
                    np.full(3, c.accel_bias_std), np.full(3, c.gyro_bias_std)]
        self.ekf.initialize(p, np.zeros(3), R_imu, np.zeros(3), np.zeros(3), std)
        for foot, (s, C) in soles.items():
            self.ekf.touch_down(foot, s, C, c.kinematic_position_std, c.kinematic_rotation_std)
        self.started = True
        self._t = t

    # ------------------------------------------------------------------ one sample
    def step(self, t: float, specific_force, angular_velocity, joint_positions,
             normal_forces: Mapping[str, float],
             contact_set: Collection[str] | None = None, joint_velocities=None,
             imu_stale: bool = False) -> BaseEstimate | None:
        """One sample at time t (s): IMU specific force (m/s^2) and rate (rad/s) in its frame, joint
        angles (rad, model order), each ankle's F/T z force (side or foot -> N) and optionally the
        motion manager's contact names.

        imu_stale (an ImuWatch said so; needs joint_velocities, rad/s): the IMU sample says nothing
        and the filter runs on leg odometry (_leg_odometry).

        None while not started: the start needs both feet loaded and flat (their kinematic tilts
        within start_sole_mismatch) and the IMU reading about g. The IMU's own orientation is not
        an input: its tilt is disturbed by the start-up sway (its filter levels on a moving robot)
        and its yaw drifts; the filter integrates the rate itself and takes the tilt from the soles."""
        c = self.config
        f = np.asarray(specific_force, dtype=float)
        w = np.asarray(angular_velocity, dtype=float)
        if f.shape != (3,) or w.shape != (3,) or not (np.all(np.isfinite(f)) and np.all(np.isfinite(w))):
            raise ValueError(f"IMU sample: specific force and rate must be 3 finite numbers each, got {f!r}, {w!r}")
        if self._t is not None and not t > self._t:
            raise ValueError(f"sample time {t} s is not after the previous one ({self._t} s)")
        soles = self.kin.soles(joint_positions)
        contact = self.contact(normal_forces, contact_set)
        if not self.started:
            at_rest = abs(np.linalg.norm(f) - G) < c.start_gravity_tolerance * G
            (_, C_l), (_, C_r) = soles.values()
            flat = np.linalg.norm(pin.log3(C_l.T @ C_r)) < c.start_sole_mismatch
            if not (at_rest and flat and all(contact.values())):
                return None
            self._start(t, soles)
            return self.estimate(w)
        ekf = self.ekf
        self._dt = t - self._t
        alone = sum(ekf.stance.values()) == 1
        odometry = self._leg_odometry(joint_positions, joint_velocities, soles) if imu_stale else None
        if odometry is not None:
            f, w = self.still_imu()
            w = w + odometry[0]
        ekf.predict(f, w, self._dt, self._q_stale if odometry is not None else self._q_core,
                    self._q_foot_alone if alone else self._q_foot)
        self._t = t
        for foot, on in contact.items():
            if on and not ekf.stance[foot]:
                ekf.touch_down(foot, *soles[foot], c.kinematic_position_std, c.kinematic_rotation_std)
            elif not on and ekf.stance[foot]:
                ekf.lift_off(foot)
        ekf.update(soles, c.kinematic_position_std, c.kinematic_rotation_std)
        if odometry is not None:
            ekf.update_velocity(odometry[1], c.kinematic_velocity_std)
        return self.estimate(w)

    def _leg_odometry(self, joint_positions, joint_velocities, soles) -> tuple[np.ndarray, np.ndarray] | None:
        """The IMU's (rate rad/s, velocity m/s) in its frame from the stance soles at rest, the mean
        over them; None with no stance sole (the IMU sample, stale or not, is all there is).

        A sole at rest in the world (Q = R C, d = p + R s constant) gives w = -w_rel and
        R^T v = -(w x s + s_dot), with (s_dot, w_rel) the sole's rates relative to the IMU."""
        if joint_velocities is None:
            raise ValueError("imu_stale needs the joint velocities (rad/s) for the leg odometry")
        stance = [foot for foot in FEET if self.ekf.stance[foot]]
        if not stance:
            return None
        rates = self.kin.sole_rates(joint_positions, joint_velocities, soles)
        w = -np.mean([rates[foot][1] for foot in stance], axis=0)
        u = -np.mean([cross(w, soles[foot][0]) + rates[foot][0] for foot in stance], axis=0)
        return w, u

    # ------------------------------------------------------------------ output
    def estimate(self, rate) -> BaseEstimate:
        """The pelvis pose and twist (module docstring) from the filter state and the gyro sample."""
        e, kin = self.ekf, self.kin
        R_bi, o = kin.imu_rotation, kin.imu_position
        R_base = e.R @ R_bi.T
        Ro = R_base @ o
        w_imu = np.asarray(rate, dtype=float) - e.bg
        w_base = R_bi @ w_imu
        p_base = e.p - Ro
        v_world = e.v - cross(R_base @ w_base, Ro)
        v_base = R_base.T @ v_world
        # first-order covariances: the outputs depend on the core errors only (its 15 x 15 block)
        Jp, Jt = self._Jp, self._Jt
        Jp[0:3, TH] = pin.skew(Ro)
        Jt[0:3, V] = R_base.T
        Jt[0:3, TH] = R_base.T @ pin.skew(e.v)
        Pc = e.P[:CORE, :CORE]
        gyro_var = self.config.gyro_noise_density ** 2 / self._dt     # per-sample gyro noise
        twist_cov = Jt @ Pc @ Jt.T + gyro_var * self._GGt
        return BaseEstimate(self._t, p_base, _quat_xyzw(R_base), v_base, w_base,
                            Jp @ Pc @ Jp.T, 0.5 * (twist_cov + twist_cov.T),
                            tuple(f for f in FEET if e.stance[f]))

    def still_imu(self) -> tuple[np.ndarray, np.ndarray]:
        """The IMU sample (m/s^2, rad/s, IMU frame) of a robot at rest under the current estimate:
        predict() then integrates no acceleration (R (f - b_a) + g = 0) and no rate (w - b_g = 0).
        A stale IMU's stand-in adds the leg odometry's rate to it (step(imu_stale=True)): this
        alone let the closed loop fall (issue 18, measured 2026-12-25)."""
        e = self.ekf
        return e.R.T @ np.array([0.0, 0.0, G]) + e.ba, e.bg.copy()

    @property
    def biases(self) -> tuple[np.ndarray, np.ndarray]:
        """(accelerometer bias m/s^2, gyro bias rad/s), IMU frame, as estimated."""
        return self.ekf.ba.copy(), self.ekf.bg.copy()


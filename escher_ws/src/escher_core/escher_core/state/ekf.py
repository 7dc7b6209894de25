"""Kinematic-inertial EKF of a legged robot's floating base with flat feet.

Bloesch et al. 2012, "State estimation for legged robots: consistent fusion of leg kinematics and
IMU", with the flat-foot orientation measurement of Rotella et al. 2014 ("State estimation for a
humanoid robot"). The IMU drives the prediction; every foot in contact is a landmark (position and
orientation in the world) that the leg kinematics measures in the IMU frame.

State: IMU position p and velocity v (world, m, m/s), orientation R (IMU -> world), accelerometer
and gyro biases b_a, b_g (IMU frame), and per foot the sole position d_i and orientation Q_i.
Errors (27): dp, dv, dth, db_a, db_g, then (dd_i, dphi_i) per foot, with R = Exp(dth) R_hat and
Q_i = Exp(dphi_i) Q_hat_i (world-frame rotation errors).

Prediction (f, w: bias-corrected specific force and rate):
    p += v dt + (R f + g) dt^2 / 2,  v += (R f + g) dt,  R <- R Exp(w dt)
    d(dv)/dt = -[R f]x dth - R db_a - R n_a,  d(dth)/dt = -R db_g - R n_g
Measurement of foot i (s_i, C_i: sole position and rotation in the IMU frame, from the encoders):
    s_i = R^T (d_i - p)          H: dp -R^T, dth R^T [d_i - p]x, dd_i R^T
    Log(C_i Q_i^T R) = 0         H: dth -R^T, dphi_i R^T
Velocity measurement (leg odometry, used while the IMU is stale; u: the IMU's velocity in its frame):
    u = R^T v                    H: dv R^T, dth R^T [v]x
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from escher_core.gravity import GRAVITY

P, V, TH, BA, BG = (slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12), slice(12, 15))
CORE = 15
I3 = np.eye(3)


class FlatFootEkf:
    """The filter state and its predict / touch-down / lift-off / update steps (module docstring)."""

    def __init__(self, feet: Sequence[str]):
        self.feet = tuple(feet)
        self.n = CORE + 6 * len(self.feet)
        self._idx = {f: (slice(CORE + 6 * i, CORE + 6 * i + 3), slice(CORE + 6 * i + 3, CORE + 6 * i + 6))
                     for i, f in enumerate(self.feet)}
        self.p, self.v, self.R = np.zeros(3), np.zeros(3), np.eye(3)
        self.ba, self.bg = np.zeros(3), np.zeros(3)
        self.d = {f: np.zeros(3) for f in self.feet}
        self.Q = {f: np.eye(3) for f in self.feet}
        self.P = np.eye(self.n)
        self.stance = {f: False for f in self.feet}
        self.last_nis = 0.0   # normalised innovation squared of the last update (consistency check)
        self._F = np.eye(CORE)          # the core block of the transition matrix (refilled per step)
        self._Rn: dict[tuple[int, float, float], np.ndarray] = {}   # measurement noise by (feet, std)

    def initialize(self, p, v, R, ba, bg, std: np.ndarray) -> None:
        """Core state and a diagonal covariance from `std` (15,): [p, v, th, b_a, b_g] per axis."""
        self.p, self.v, self.R = np.array(p, float), np.array(v, float), np.array(R, float)
        self.ba, self.bg = np.array(ba, float), np.array(bg, float)
        self.P = np.eye(self.n)
        self.P[:CORE, :CORE] = np.diag(np.asarray(std, float) ** 2)
        self.stance = {f: False for f in self.feet}

    # ------------------------------------------------------------------ prediction
    def predict(self, specific_force, rate, dt: float, q_core: np.ndarray, q_foot: np.ndarray) -> None:
        """Propagate by dt s with the IMU sample (m/s^2, rad/s, IMU frame). q_core (15,): variance
        rates of the core errors' noises per axis [0, n_a, n_g, n_ba, n_bg] (per s); q_foot (6,):
        a stance foot's variance rates per world axis [position x y z, rotation x y z] (m^2/s,
        rad^2/s; on level ground world z is the sole's normal, the axis a flat sole yaws about)."""
        f = np.asarray(specific_force, float) - self.ba
        w = np.asarray(rate, float) - self.bg
        R = self.R
        Rf = R @ f
        a = Rf + GRAVITY
        self.p = self.p + self.v * dt + 0.5 * a * dt * dt
        self.v = self.v + a * dt
        self.R = R @ pin.exp3(w * dt)
        F = self._F
        sk = pin.skew(Rf)
        F[P, V] = I3 * dt
        F[P, TH] = -0.5 * sk * dt * dt
        F[P, BA] = -0.5 * R * dt * dt
        F[V, TH] = -sk * dt
        F[V, BA] = -R * dt
        F[TH, BG] = -R * dt
        # only the blocks F touches: rows/columns of the core (the feet rows are identity)
        self.P[:CORE] = F @ self.P[:CORE]
        self.P[:, :CORE] = self.P[:, :CORE] @ F.T
        self.P[np.diag_indices(CORE)] += np.asarray(q_core, float) * dt
        for foot, (ip, ir) in self._idx.items():
            if self.stance[foot]:
                self.P[ip, ip] += np.diag(q_foot[0:3]) * dt
                self.P[ir, ir] += np.diag(q_foot[3:6]) * dt
        self.P = 0.5 * (self.P + self.P.T)

    # ------------------------------------------------------------------ contact changes
    def touch_down(self, foot: str, s, C, std_p: float, std_r: float) -> None:
        """Add foot `foot` as a landmark where the kinematics (s, C: sole in the IMU frame) puts it:
        d = p + R s, Q = R C, covariance by augmentation (dd = dp - [R s]x dth, dphi = dth)."""
        ip, ir = self._idx[foot]
        Rs = self.R @ np.asarray(s, float)
        self.d[foot] = self.p + Rs
        self.Q[foot] = self.R @ np.asarray(C, float)
        J = np.zeros((6, self.n))
        J[0:3, P] = I3
        J[0:3, TH] = -pin.skew(Rs)
        J[3:6, TH] = I3
        rows = np.r_[np.arange(ip.start, ip.stop), np.arange(ir.start, ir.stop)]
        self._decouple(rows)
        JP = J @ self.P
        self.P[rows, :] = JP
        self.P[:, rows] = JP.T
        noise = np.diag(np.r_[np.full(3, std_p ** 2), np.full(3, std_r ** 2)])
        self.P[np.ix_(rows, rows)] = JP @ J.T + noise
        self.stance[foot] = True

    def lift_off(self, foot: str) -> None:
        """The foot no longer anchors the base: its states leave the filter (decoupled, unit variance)."""
        ip, ir = self._idx[foot]
        self._decouple(np.r_[np.arange(ip.start, ip.stop), np.arange(ir.start, ir.stop)])
        self.stance[foot] = False

    def _decouple(self, rows: np.ndarray) -> None:
        self.P[rows, :] = 0.0
        self.P[:, rows] = 0.0
        self.P[rows, rows] = 1.0

    # ------------------------------------------------------------------ measurement
    def update(self, soles: dict, std_p: float, std_r: float) -> None:
        """Leg-kinematics update with every stance foot in `soles` (foot -> (s, C) in the IMU frame)."""
        feet = [f for f in self.feet if self.stance[f] and f in soles]
        if not feet:
            return
        m = 6 * len(feet)
        H = np.zeros((m, self.n))
        y = np.zeros(m)
        Rt = self.R.T
        for k, foot in enumerate(feet):
            s, C = soles[foot]
            ip, ir = self._idx[foot]
            r = slice(6 * k, 6 * k + 3)
            o = slice(6 * k + 3, 6 * k + 6)
            delta = self.d[foot] - self.p
            y[r] = np.asarray(s, float) - Rt @ delta
            y[o] = pin.log3(np.asarray(C, float) @ self.Q[foot].T @ self.R)
            H[r, P] = -Rt
            H[r, TH] = Rt @ pin.skew(delta)
            H[r, ip] = Rt
            H[o, TH] = -Rt
            H[o, ir] = Rt
        key = (len(feet), std_p, std_r)
        if key not in self._Rn:
            self._Rn[key] = np.diag(np.tile(np.r_[np.full(3, std_p ** 2), np.full(3, std_r ** 2)], len(feet)))
        PHt = self.P @ H.T
        S = H @ PHt + self._Rn[key]
        S_inv = np.linalg.inv(0.5 * (S + S.T))
        K = PHt @ S_inv
        dx = K @ y
        self.last_nis = float(y @ S_inv @ y) / m
        # P - K S K^T with the optimal gain (= (I - K H) P), symmetrised: S is positive definite
        # and the update only removes variance, so P stays positive definite
        self.P = self.P - K @ PHt.T
        self.P = 0.5 * (self.P + self.P.T)
        self._inject(dx)

    def update_velocity(self, u, std: float) -> None:
        """Velocity update (module docstring): u (3,) m/s, the IMU origin's velocity in the IMU frame
        as the leg kinematics give it, with `std` m/s per axis."""
        H = np.zeros((3, self.n))
        Rt = self.R.T
        H[:, V] = Rt
        H[:, TH] = Rt @ pin.skew(self.v)
        y = np.asarray(u, float) - Rt @ self.v
        PHt = self.P @ H.T
        S = H @ PHt + np.eye(3) * std ** 2
        K = PHt @ np.linalg.inv(0.5 * (S + S.T))
        self.P = self.P - K @ PHt.T
        self.P = 0.5 * (self.P + self.P.T)
        self._inject(K @ y)

    def _inject(self, dx: np.ndarray) -> None:
        self.p = self.p + dx[P]
        self.v = self.v + dx[V]
        self.R = pin.exp3(dx[TH]) @ self.R
        self.ba = self.ba + dx[BA]
        self.bg = self.bg + dx[BG]
        for foot, (ip, ir) in self._idx.items():
            if self.stance[foot]:
                self.d[foot] = self.d[foot] + dx[ip]
                self.Q[foot] = pin.exp3(dx[ir]) @ self.Q[foot]

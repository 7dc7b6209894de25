"""The whole-body QP of the momentum controller (thesis eq. 3.9-3.13, 4.3-4.5), solved by OSQP.

Variable x = [qdd (nv = 44); rho (16 per contact: 4 corner points x 4 pyramid basis vectors)].

Constraints (rows of A, l <= A x <= u):
- floating-base dynamics (6 rows, equality): M_b qdd + h_b = J_c,b^T B rho  -- the first six rows
  of eq. 4.1, equivalent to the centroidal dynamics eq. 4.3;
- torque limits (nj rows, eq. 3.12): -tau_max <= M_j qdd + h_j - J_c,j^T B rho <= tau_max;
- contact availability and maximum total force (one row per contact): sum(rho_c) <= w_c F_max,c
  (w_c in [0, 1] from the motion manager; sum(rho) bounds |f| since the basis vectors are unit);
- unilaterality (eq. 4.4): rho >= 0;
- joint position limits over a horizon T (eq. 3.11): q_lo <= q + T qdot + T^2/2 qdd <= q_hi.

Costs: sum of the tasks' weighted least-squares terms + lambda_qdd |qdd|^2 + lambda_rho |rho|^2
(eq. 3.9).  The sparsity of P and A is fixed at construction (structural zeros of M and of the
contact Jacobians, the tasks' column sets); every tick only the values change (OSQP update,
warm start).
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import osqp
import scipy.sparse as sp

from escher_core.contact.pyramid import N_BASIS, pyramid_basis
from escher_core.control.tasks.base import CostTerm, QpLayout

INF = 1e30


@dataclass
class QpSolution:
    x: np.ndarray
    status: str
    ok: bool                 # solved and within the accepted constraint violation
    iterations: int
    max_violation: float     # largest residual of l <= A x <= u (N, N m, rad/s^2)
    solve_time: float        # s, OSQP only


def _csc_pattern(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(rows, cols, indptr) of a boolean mask in CSC order."""
    cols, rows = np.nonzero(mask.T)
    indptr = np.zeros(mask.shape[1] + 1, dtype=np.int64)
    np.add.at(indptr, cols + 1, 1)
    return rows, cols, np.cumsum(indptr)


class WholeBodyQP:
    """Fixed-structure QP for one set of contacts."""

    def __init__(self, model, contacts: tuple[str, ...], cost_columns, *, lambda_qdd: float,
                 lambda_rho: float, max_force: dict[str, float], joint_horizon: float,
                 qdd_max: float, eps_abs: float = 1e-5, eps_rel: float = 1e-5,
                 max_iter: int = 4000, polish: bool = False, max_violation: float = 1e-2):
        self.model = model
        self.layout = L = QpLayout(model.nv, contacts, n_points=4)
        nv, nj, nc = model.nv, model.nj, len(contacts)
        for c in contacts:
            if c not in model.contacts:
                raise ValueError(f"unknown contact {c!r}; known: {model.contact_names}")
            if model.contacts[c].points.shape[0] * N_BASIS != L.n_rho_per_contact:
                raise ValueError(f"contact {c!r} must have 4 corner points")
        self.contacts = tuple(contacts)
        self.nx = L.nx
        self.lambda_qdd, self.lambda_rho = float(lambda_qdd), float(lambda_rho)
        self.max_force = dict(max_force)
        self.T = float(joint_horizon)
        self.qdd_max = float(qdd_max)
        self.max_violation = float(max_violation)
        self.support = {c: model.jacobian_support(c) for c in contacts}

        # ---- cost pattern (upper triangle)
        pm = np.eye(self.nx, dtype=bool)
        for cols in cost_columns:
            cols = np.asarray(cols)
            pm[np.ix_(cols, cols)] = True
        pm = np.triu(pm)
        self._pr, self._pc, p_indptr = _csc_pattern(pm)
        self._P = np.zeros((self.nx, self.nx))
        self._q = np.zeros(self.nx)
        self._reg = np.concatenate([np.full(nv, self.lambda_qdd), np.full(L.n_rho, self.lambda_rho)])

        # ---- constraint pattern
        self.r_force = nv
        self.r_rho = nv + nc
        self.r_qdd = self.r_rho + L.n_rho
        self.m = self.r_qdd + nj
        am = np.zeros((self.m, self.nx), dtype=bool)
        am[0:nv, 0:nv] = model.mass_matrix_pattern()
        self._A = np.zeros((self.m, self.nx))
        for i, c in enumerate(contacts):
            rc = L.rho_cols(c)
            am[np.ix_(self.support[c], rc)] = True
            am[self.r_force + i, rc] = True
            self._A[self.r_force + i, rc] = 1.0
        am[self.r_rho:self.r_qdd, nv:] = np.eye(L.n_rho, dtype=bool)
        self._A[self.r_rho:self.r_qdd, nv:] = np.eye(L.n_rho)
        am[self.r_qdd:, 6:nv] = np.eye(nj, dtype=bool)
        self._A[self.r_qdd:, 6:nv] = np.eye(nj)
        self._ar, self._ac, a_indptr = _csc_pattern(am)
        self._l = np.zeros(self.m)
        self._u = np.zeros(self.m)
        self._l[self.r_rho:self.r_qdd] = 0.0
        self._u[self.r_rho:self.r_qdd] = INF
        self._l[self.r_force:self.r_rho] = 0.0
        self._p_struct = (p_indptr, pm.sum())
        self._a_struct = (a_indptr, am.sum())
        self._settings = dict(eps_abs=eps_abs, eps_rel=eps_rel, max_iter=int(max_iter), polishing=bool(polish),
                              warm_starting=True, verbose=False, adaptive_rho_interval=25,
                              check_termination=10)
        self._solver = None
        self._x0 = None
        self._restore_iter = False
        self.last_solve_time = 0.0
        self.last_x: np.ndarray | None = None
        self._G = {c: np.zeros((6, L.n_rho_per_contact)) for c in contacts}
        self._jtg_ix = {c: np.ix_(self.support[c], L.rho_cols(c)) for c in contacts}
        self._force_row = {c: self.r_force + i for i, c in enumerate(contacts)}
        self._diag = np.diag_indices(self.nx)
        self._term_ix: dict[bytes, tuple] = {}
        self._basis_cache: dict[float, np.ndarray] = {}

    # ------------------------------------------------------------------ helpers
    def _basis(self, mu: float) -> np.ndarray:
        b = self._basis_cache.get(mu)
        if b is None:
            if len(self._basis_cache) > 64:   # mu changes at run time (estimator): keep it small
                self._basis_cache.clear()
            b = self._basis_cache[mu] = pyramid_basis(mu)
        return b

    def world_wrench_map(self, contact: str, mu: float) -> np.ndarray:
        """G (6, 16): [force; moment about the contact frame origin] in world axes = G @ rho.

        Computed from the model's last update() (build() fills them each tick).
        """
        model = self.model
        p, R = model.contact_pose[contact]
        Bw = R @ self._basis(mu)                                   # (3, 4)
        r = model.contacts[contact].points @ R.T                   # (4, 3), from the frame origin
        G = self._G[contact]
        n = r.shape[0]
        G[0:3].reshape(3, n, N_BASIS)[:] = Bw[:, None, :]
        # moment of basis vector m at point i: r_i x B_m (written out: np.cross is slow for this)
        rx, ry, rz = r[:, 0:1], r[:, 1:2], r[:, 2:3]               # (4, 1)
        bx, by, bz = Bw[0:1], Bw[1:2], Bw[2:3]                     # (1, 4)
        G[3] = (ry * bz - rz * by).reshape(-1)
        G[4] = (rz * bx - rx * bz).reshape(-1)
        G[5] = (rx * by - ry * bx).reshape(-1)
        return G

    # ------------------------------------------------------------------ one tick
    def build(self, terms: list[CostTerm], mu: dict[str, float], availability: dict[str, float]) -> None:
        """Fill P, q, A, l, u from the model's last update() and the task terms."""
        model, L = self.model, self.layout
        nv = model.nv
        P, qv = self._P, self._q
        P[:] = 0.0
        qv[:] = 0.0
        P[self._diag] = self._reg
        for t in terms:
            w = t.weight
            if t.diagonal:
                aw = t.A * w
                P[t.cols, t.cols] += t.A * aw
                qv[t.cols] -= aw * t.b
                continue
            Aw = t.A * w[:, None] if np.ndim(w) else t.A * w
            c0, n = int(t.cols[0]), t.cols.size
            if int(t.cols[-1]) - c0 == n - 1:          # contiguous columns: plain slices
                P[c0:c0 + n, c0:c0 + n] += t.A.T @ Aw
                qv[c0:c0 + n] -= Aw.T @ t.b
            else:
                key = t.cols.tobytes()
                ix = self._term_ix.get(key)
                if ix is None:
                    ix = self._term_ix[key] = np.ix_(t.cols, t.cols)
                P[ix] += t.A.T @ Aw
                qv[t.cols] -= Aw.T @ t.b
        # constraints
        A, l, u = self._A, self._l, self._u
        A[0:nv, 0:nv] = model.M
        for c in self.contacts:
            G = self.world_wrench_map(c, mu[c])
            s = self.support[c]
            A[self._jtg_ix[c]] = -(model.contact_J[c][:, s].T @ G)
            u[self._force_row[c]] = max(0.0, min(1.0, availability[c])) * self.max_force[c]
        h = model.h
        l[0:6] = -h[0:6]
        u[0:6] = -h[0:6]
        tau_max = model.effort_limits
        l[6:nv] = -tau_max - h[6:]
        u[6:nv] = tau_max - h[6:]
        T = self.T
        q, v = model.q[7:], model.v[6:]
        lo = 2.0 * (model.lower_limits - q - T * v) / (T * T)
        hi = 2.0 * (model.upper_limits - q - T * v) / (T * T)
        l[self.r_qdd:] = np.clip(lo, -self.qdd_max, self.qdd_max)
        u[self.r_qdd:] = np.clip(hi, -self.qdd_max, self.qdd_max)
        bad = l[self.r_qdd:] > u[self.r_qdd:]
        if np.any(bad):   # only possible when a joint is far outside its limits: allow no push outward
            u[self.r_qdd:][bad] = l[self.r_qdd:][bad] = np.where(lo[bad] > 0, self.qdd_max, -self.qdd_max)

    def solve(self) -> QpSolution:
        Px = self._P[self._pr, self._pc]
        Ax = self._A[self._ar, self._ac]
        t0 = time.perf_counter()
        if self._solver is None:
            P = sp.csc_matrix((Px, self._pr, self._p_struct[0]), shape=(self.nx, self.nx))
            A = sp.csc_matrix((Ax, self._ar, self._a_struct[0]), shape=(self.m, self.nx))
            self._solver = osqp.OSQP()
            cold = self._x0 is None
            settings = dict(self._settings)
            if cold:   # no previous solution to start from: give the very first solve more room
                settings["max_iter"] = 20 * settings["max_iter"]
            self._solver.setup(P, self._q, A, self._l, self._u, **settings)
            if not cold:
                self._solver.warm_start(x=self._x0)
                self._x0 = None
            self._restore_iter = cold
        else:
            self._solver.update(q=self._q, l=self._l, u=self._u, Px=Px, Ax=Ax)
        res = self._solver.solve(raise_error=False)
        dt = time.perf_counter() - t0
        self.last_solve_time = dt
        if self._restore_iter:
            self._solver.update_settings(max_iter=self._settings["max_iter"])
            self._restore_iter = False
        x = np.array(res.x, dtype=float)
        status = str(res.info.status)
        if x.shape != (self.nx,) or not np.all(np.isfinite(x)):
            return QpSolution(np.zeros(self.nx), status, False, int(res.info.iter), np.inf, dt)
        self.last_x = x
        self.last_Ax = r = self._A @ x
        viol = float(max(0.0, np.max(self._l - r), np.max(r - self._u)))
        ok = res.info.status_val in (1, 2) and viol <= self.max_violation
        return QpSolution(x, status, ok, int(res.info.iter), viol, dt)

    def generalized_forces(self) -> np.ndarray:
        """M qdd + h - J_c^T B rho (nv,) of the last solution: 0 on the base rows, tau on the joints."""
        return self.last_Ax[:self.model.nv] + self.model.h

    def warm_start_from(self, other: "WholeBodyQP") -> None:
        """Start the next solve from another QP's last solution (qdd, and rho of shared contacts)."""
        if other.last_x is None:
            return
        x0 = np.zeros(self.nx)
        nv = self.model.nv
        x0[:nv] = other.last_x[:nv]
        for c in self.contacts:
            if c in other.contacts:
                x0[self.layout.rho(c)] = other.last_x[other.layout.rho(c)]
        if self._solver is None:
            self._x0 = x0
        else:
            self._solver.warm_start(x=x0)

"""The whole-body QP of the momentum controller (thesis eq. 3.9-3.13, 4.1-4.5), solved by DAQP.

The tasks see x = [qdd (nv = 44); w_c (6 per loaded contact)], where w_c = [f; m about the contact
frame origin] is the contact's wrench in its own frame. The thesis' variables are the 16 rho of
each contact (4 corners x 4 pyramid basis vectors, w_c = G_c rho_c, eq. 3.8); the rho >= 0 of
eq. 4.4 is the same set as H_c w_c <= 0, the 16 faces of the contact wrench cone
(escher_core/contact/wrench_cone.py), so the wrench form is an exact reformulation with 10 fewer
variables per contact.

The floating-base rows of eq. 4.1, M_b qdd + h_b = sum_c J_c,b^T Ad_c w_c (equivalent to the
centroidal dynamics eq. 4.3), are solved for the base acceleration: qdd_b = E z + e with the
solver's variable z = [qdd_j (nj); w] (the 6 x 6 M_bb is the whole robot's inertia: always
invertible). What remains, on z:
- torque limits (eq. 3.12): -tau_max <= C_tau z + c_tau <= tau_max (nj rows);
- the contact wrench cones: H_c w_c <= 0 (16 rows per contact);
- joint position limits over a horizon T (eq. 3.11), bounds on qdd_j:
  q_lo <= q + T qdot + T^2/2 qdd_j <= q_hi;
- contact availability and force limit, bounds on f_z: 0 <= f_z <= a_c F_max,c / sqrt(1 + mu^2)
  (that is sum(rho_c) <= a_c F_max,c, as every basis vector has normal part 1 / sqrt(1 + mu^2)).

Cost: the tasks' weighted least-squares terms + lambda_qdd |qdd|^2 + lambda_rho |rho|^2 (eq. 3.9),
the last as the cost of the least-norm rho giving w_c: lambda_rho w_c^T (G_c G_c^T)^-1 w_c.
DAQP (dual active set, exact) solves the dense 56-variable problem of two feet and a hand, from
scratch every tick.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import daqp
import numpy as np
from scipy.linalg.lapack import dposv

from escher_core.contact.pyramid import contact_wrench_matrix, pyramid_basis
from escher_core.contact.wrench_cone import N_FACES, wrench_cone_faces
from escher_core.control.tasks.base import CostTerm, QpLayout

NB = 6                     # floating-base coordinates of qdd, eliminated
EQUALITY = 5               # DAQP sense: active and immutable
OK_EXITFLAGS = (1, 2)      # DAQP: optimal, soft optimal
RIDGE = 1e-9               # added to G G^T before inverting (a frictionless contact has rank 3)


@dataclass
class QpSolution:
    x: np.ndarray            # [qdd; w] in the layout
    status: str
    ok: bool                 # solved and within the accepted constraint violation
    iterations: int
    max_violation: float     # largest residual of the constraints (N m, N, rad/s^2)
    solve_time: float        # s, the solver only
    tau: np.ndarray | None = None   # (nj,) N m, M_j qdd + h_j - J_j^T w (unclipped)


class ContactCone:
    """A contact's constant data for one mu: cone faces and the rho cost of its wrench."""

    def __init__(self, points: np.ndarray, mu: float, lambda_rho: float):
        self.mu = float(mu)
        self.faces = wrench_cone_faces(points, mu)
        G = contact_wrench_matrix(points, pyramid_basis(mu), np.zeros(3))
        self.cost = lambda_rho * np.linalg.inv(G @ G.T + RIDGE * np.eye(6))
        self.normal_scale = 1.0 / np.sqrt(1.0 + self.mu * self.mu)   # f_z per unit of sum(rho)


class WholeBodyQP:
    """The QP for one set of loaded contacts (its sizes fixed; values change every tick)."""

    def __init__(self, model, contacts: tuple[str, ...], *, lambda_qdd: float, lambda_rho: float,
                 max_force: dict[str, float], joint_horizon: float, qdd_max: float,
                 max_violation: float = 1e-2, max_iter: int = 4000, primal_tol: float = 1e-6):
        for c in contacts:
            if c not in model.contacts:
                raise ValueError(f"unknown contact {c!r}; known: {model.contact_names}")
        self.model = model
        self.layout = L = QpLayout(model.nv, contacts)
        self.contacts = tuple(contacts)
        nv, nj, nc = model.nv, model.nj, len(contacts)
        self.nx, self.nz = L.nx, L.nx - NB
        nz = self.nz
        self.lambda_qdd, self.lambda_rho = float(lambda_qdd), float(lambda_rho)
        self.max_force = [float(max_force[c]) for c in contacts]
        self.T = float(joint_horizon)
        self.qdd_max = float(qdd_max)
        self.max_violation = float(max_violation)
        self._settings = dict(iter_limit=int(max_iter), primal_tol=float(primal_tol))
        self.m = NB + nj + N_FACES * nc            # constraint rows (base dynamics included)
        self._mus: tuple[float, ...] | None = None     # the frictions of the cone rows now set
        # [M | -J_c^T Ad_c | h]: the generalized force of x is D[:, :nx] x + h
        self._D = np.zeros((nv, self.nx + 1))
        self._w = [L.wrench(c) for c in contacts]
        # solver rows: nj torque rows, then 16 cone rows per contact; bounds on every z first
        self._A = np.zeros((nj + N_FACES * nc, nz))
        self._bu, self._bl = np.full(nz + self._A.shape[0], np.inf), np.full(nz + self._A.shape[0], -np.inf)
        self._ub, self._hi = self._bu[:nz], self._bu[nz:]
        self._lb, self._lo = self._bl[:nz], self._bl[nz:]
        self._hi[nj:] = 0.0
        self._fz = np.array([s.start - NB + 2 for s in self._w])
        self._lb[self._fz] = 0.0
        self._sense = np.zeros(nz + self._A.shape[0], dtype=np.int32)
        self._held = False                          # a joint limit turned into an equality
        self._reg_rows = np.hstack([np.sqrt(self.lambda_qdd) * np.eye(NB), np.zeros((NB, self.nx + 1 - NB))])
        self._limit_scale = (2.0 / (self.T * self.T), 2.0 / self.T)
        self.last_x: np.ndarray | None = None
        self.last_solve_time = 0.0

    # ------------------------------------------------------------------ one tick
    def build(self, terms: list[CostTerm], mu: dict[str, float], availability: dict[str, float]) -> None:
        """The solver's problem on z from the model's last update() and the task terms."""
        model = self.model
        nv, nj = model.nv, model.nj
        D = self._D
        D[:, :nv] = model.M
        D[:, -1] = model.h
        for c, s in zip(self.contacts, self._w):
            D[:, s] = model.contact_J_local[c].T           # J_c^T Ad_c = J_local^T (contact axes)
        D[:, nv:-1] *= -1.0
        # base rows: M_bb qdd_b + D_bz z + h_b = 0  ->  qdd_b = E z + e, [E | e] = -M_bb^-1 [D_bz | h_b]
        _, Ee, info = dposv(D[:NB, :NB], D[:NB, NB:])
        if info != 0:
            raise ValueError(f"the base inertia M_bb is not positive definite (LAPACK dposv info {info})")
        Ee *= -1.0
        self._Ee = Ee
        # generalized joint forces: tau = [D_jz | h_j] [z; 1] + D_jb [E | e] [z; 1]
        tau_map = D[NB:, NB:] + D[NB:, :NB] @ Ee
        self._A[:nj] = tau_map[:, :-1]
        self._c_tau = c_tau = tau_map[:, -1]
        tau_max = model.effort_limits
        np.subtract(-tau_max, c_tau, out=self._lo[:nj])
        np.subtract(tau_max, c_tau, out=self._hi[:nj])
        self._cost(terms, Ee)
        self._bounds()
        mus = tuple(mu[c] for c in self.contacts)
        if mus != self._mus:
            self._set_cones(mus)
        self._H[nj:, nj:] += self._wrench_cost
        scale = [max(0.0, min(1.0, availability[c])) for c in self.contacts]
        self._ub[self._fz] = np.multiply(scale, self._fz_max)

    def _set_cones(self, mus: tuple[float, ...]) -> None:
        """The cone rows, the wrench cost blocks and the f_z limits of the contacts at friction mus."""
        nj = self.model.nj
        self._wrench_cost = np.zeros((self.nz - nj, self.nz - nj))
        self._fz_max = np.zeros(len(self.contacts))
        for i, (c, mu) in enumerate(zip(self.contacts, mus)):
            cone = ContactCone(self.model.contacts[c].points, mu, self.lambda_rho)
            r = nj + N_FACES * i
            self._A[r:r + N_FACES] = 0.0
            self._A[r:r + N_FACES, nj + 6 * i:nj + 6 * (i + 1)] = cone.faces
            self._wrench_cost[6 * i:6 * (i + 1), 6 * i:6 * (i + 1)] = cone.cost
            self._fz_max[i] = self.max_force[i] * cone.normal_scale
        self._mus = mus

    def _cost(self, terms: list[CostTerm], Ee: np.ndarray) -> None:
        """H, f of 1/2 z^T H z + f^T z = the terms' sum of w |A x - b|^2 / 2 + regularisation, with
        x = [E z + e; z]: each term's rows [A | -b] on [x; 1], stacked, scaled by sqrt(w)."""
        rows, dense, diagonal = 0, [], []
        for t in terms:
            cols = t.cols
            if t.diagonal and cols[0] >= NB:                # a diagonal on z's own columns
                diagonal.append((cols[0] - NB, cols.size, t))
                continue
            n = cols.size if t.diagonal else t.A.shape[0]
            dense.append((rows, n, t))
            rows += n
        S = np.zeros((rows + NB, self.nx + 1))
        S[rows:] = self._reg_rows                         # lambda_qdd |qdd_b|^2
        weights = np.ones(rows + NB)
        for r, n, t in dense:
            cols = t.cols
            c0 = cols[0]
            A = np.diag(t.A) if t.diagonal else t.A
            if cols[-1] - c0 == cols.size - 1:            # contiguous columns: a plain slice
                S[r:r + n, c0:c0 + cols.size] = A
            else:
                S[r:r + n, cols] = A
            S[r:r + n, -1] = t.b
            weights[r:r + n] = t.weight
        S[:rows, -1] *= -1.0
        S *= np.sqrt(weights)[:, None]
        Sz = S[:, NB:] + S[:, :NB] @ Ee                   # [S_z + S_b E | S_b e - b]
        Haug = Sz.T @ Sz
        nz = self.nz
        self._H = H = np.ascontiguousarray(Haug[:nz, :nz])
        self._f = f = Haug[:nz, nz].copy()
        Hd = H.reshape(-1)[::nz + 1]                      # the diagonal, as a view
        Hd[:self.model.nj] += self.lambda_qdd
        for z0, n, t in diagonal:
            wa = t.weight * t.A
            Hd[z0:z0 + n] += wa * t.A
            f[z0:z0 + n] -= wa * t.b

    def _bounds(self) -> None:
        """Joint position limits over the horizon T as bounds on qdd_j (eq. 3.11)."""
        model = self.model
        nj = model.nj
        a, b = self._limit_scale
        bv = b * model.v[NB:]
        lo, hi = self._lb[:nj], self._ub[:nj]
        np.subtract(a * (model.lower_limits - model.q[7:]), bv, out=lo)
        np.subtract(a * (model.upper_limits - model.q[7:]), bv, out=hi)
        qm = self.qdd_max
        lo.clip(-qm, qm, out=lo)
        hi.clip(-qm, qm, out=hi)
        bad = lo > hi
        if bad.any():   # only possible when a joint is far outside its limits: allow no push outward
            lo[bad] = hi[bad] = np.where(lo[bad] > 0, qm, -qm)
            self._sense[:nj] = np.where(bad, EQUALITY, 0)
            self._held = True
        elif self._held:
            self._sense[:nj] = 0
            self._held = False

    def solve(self) -> QpSolution:
        t0 = time.perf_counter()
        z, _, flag, info = daqp.solve(self._H, self._f, self._A, self._bu, self._bl, self._sense,
                                       **self._settings)
        dt = time.perf_counter() - t0
        self.last_solve_time = dt
        status = "solved" if flag in OK_EXITFLAGS else f"daqp exitflag {flag}"
        if flag not in OK_EXITFLAGS or not math.isfinite(z.sum()):
            return QpSolution(np.zeros(self.nx), status, False, int(info.get("iterations", 0)), np.inf, dt)
        nz = self.nz
        r = np.empty(self._bu.size)
        r[:nz] = z
        np.matmul(self._A, z, out=r[nz:])
        viol = max(0.0, float((self._bl - r).max()), float((r - self._bu).max()))
        x = np.empty(self.nx)
        x[:NB] = self._Ee[:, :-1] @ z + self._Ee[:, -1]
        x[NB:] = z
        self.last_x = x
        tau = r[nz:nz + self.model.nj] + self._c_tau
        return QpSolution(x, status, viol <= self.max_violation, int(info["iterations"]), viol, dt, tau)

    def problem(self) -> dict:
        """The last built problem on z (tools/qp_solvers.py): min 1/2 z'Hz + f'z subject to
        bl <= [z; A z] <= bu (bounds on every z first); x = [E z + e; z]; tau = A[:nj] z + c_tau."""
        return dict(H=self._H.copy(), f=self._f.copy(), A=self._A.copy(), bu=self._bu.copy(), bl=self._bl.copy(),
                    sense=self._sense.copy(), Ee=self._Ee.copy(), c_tau=self._c_tau.copy(), nj=self.model.nj)

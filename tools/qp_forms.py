"""Formulations of the momentum controller's QP, built from a dump of tools/qp_dump.py.

Every formulation is one `Qp`: minimise 1/2 y'Py + q'y subject to l <= A y <= u (rows with l == u
are equalities) and lb <= y <= ub, with the joint torques tau = T y + t of its solution (N m),
so that solutions of different formulations can be compared by the torques they command.

    full      the controller's QP as it is: y = [qdd (44); rho (16 per contact)], every
              constraint a row of A (6 base-dynamics equalities, 38 torque limits, 1 force
              limit per contact, 16 rho >= 0 rows per contact, 38 joint-position limit rows)
    bounds    the same variables; the single-variable rows (rho >= 0, joint-position limits
              on qdd_j) as variable bounds
    elim      bounds, with qdd's 6 base rows eliminated through the floating-base dynamics
              M_bb qdd_b + M_bj qdd_j - (J^T G)_b rho = -h_b (6x6 solve): y = [qdd_j; rho]
    wrench    the 16 rho of a contact replaced by its 6-D wrench w = G rho (world axes, about
              the contact frame origin): rho >= 0 becomes the face inequalities of the contact
              wrench cone (the same cone: exact), every row and cost of rho maps through the
              pseudo-inverse of G (exact for the rows: they lie in G's row space); the cost of w
              is the cost of the least-norm rho giving w (only the 1e-6 rho regularisation
              changes meaning)
    wrench_elim   wrench with the base rows eliminated as in elim
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import ConvexHull

INF_IN = 1e29          # the dump's "no bound" is 1e30


@dataclass
class Qp:
    P: np.ndarray
    q: np.ndarray
    A: np.ndarray
    l: np.ndarray
    u: np.ndarray
    lb: np.ndarray | None = None
    ub: np.ndarray | None = None
    T: np.ndarray | None = None       # tau = T y + t
    t: np.ndarray | None = None
    build_s: float = 0.0              # s spent building this form from the controller's QP
    info: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        return self.P.shape[0]

    @property
    def eq(self) -> np.ndarray:
        return self.l == self.u

    def objective(self, y: np.ndarray) -> float:
        return float(0.5 * y @ self.P @ y + self.q @ y)

    def violation(self, y: np.ndarray) -> float:
        r = self.A @ y
        v = max(0.0, float(np.max(self.l - r, initial=0.0)), float(np.max(r - self.u, initial=0.0)))
        if self.lb is not None:
            v = max(v, float(np.max(self.lb - y, initial=0.0)), float(np.max(y - self.ub, initial=0.0)))
        return v

    def tau(self, y: np.ndarray) -> np.ndarray:
        return self.T @ y + self.t

    def sizes(self) -> str:
        nb = 0 if self.lb is None else int(np.sum(np.isfinite(self.lb)) + np.sum(np.isfinite(self.ub)))
        return f"{self.n} var, {int(self.eq.sum())} eq + {int((~self.eq).sum())} ineq rows, {nb} bounds"


def _clean(v: np.ndarray) -> np.ndarray:
    v = np.array(v, dtype=float)
    v[v >= INF_IN] = np.inf
    v[v <= -INF_IN] = -np.inf
    return v


def full(d: dict, k: int) -> Qp:
    """Tick k of the dump, as the controller gave it to OSQP."""
    nv = int(d["nv"])
    A, h = d["A"][k], d["h"][k]
    return Qp(d["P"][k], d["q"][k], A, _clean(d["l"][k]), _clean(d["u"][k]),
              T=A[6:nv], t=h[6:], info={"x_ctrl": d["x"][k], "solve_s_ctrl": float(d["solve_s"][k])})


def single_variable_rows(A: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(rows, their variable) of the rows of A with exactly one nonzero, equal to 1."""
    nnz = (A != 0).sum(axis=1)
    rows = np.nonzero((nnz == 1) & (np.abs(A).sum(axis=1) == 1.0) & (A.max(axis=1) == 1.0))[0]
    return rows, A[rows].argmax(axis=1)


def bounds(qp: Qp) -> Qp:
    t0 = time.perf_counter()
    rows, var = single_variable_rows(qp.A)
    lb, ub = np.full(qp.n, -np.inf), np.full(qp.n, np.inf)
    np.maximum.at(lb, var, qp.l[rows])
    np.minimum.at(ub, var, qp.u[rows])
    keep = np.setdiff1d(np.arange(qp.A.shape[0]), rows)
    return Qp(qp.P, qp.q, qp.A[keep], qp.l[keep], qp.u[keep], lb, ub, qp.T, qp.t,
              qp.build_s + time.perf_counter() - t0)


def eliminate_base(qp: Qp, nb: int = 6) -> Qp:
    """Eliminate y[:nb] through the first nb rows (equalities, A[:nb, :nb] invertible: M_bb)."""
    t0 = time.perf_counter()
    E, e = qp.A[:nb], qp.l[:nb]
    if not np.all(qp.eq[:nb]):
        raise ValueError("the first rows must be the base-dynamics equalities")
    Eb_inv = np.linalg.inv(E[:, :nb])                  # M_bb^-1 (6x6)
    n = qp.n
    S = np.zeros((n, n - nb))                          # y = S z + s
    S[:nb] = -Eb_inv @ E[:, nb:]
    S[nb:] = np.eye(n - nb)
    s = np.zeros(n)
    s[:nb] = Eb_inv @ e
    P = S.T @ qp.P @ S
    q = S.T @ (qp.P @ s + qp.q)
    A = qp.A[nb:] @ S
    r = qp.A[nb:] @ s
    lb = None if qp.lb is None else qp.lb[nb:]
    ub = None if qp.ub is None else qp.ub[nb:]
    if qp.lb is not None and (np.any(np.isfinite(qp.lb[:nb])) or np.any(np.isfinite(qp.ub[:nb]))):
        raise ValueError("eliminated variables must be free")
    out = Qp(0.5 * (P + P.T), q, A, qp.l[nb:] - r, qp.u[nb:] - r, lb, ub, qp.T @ S, qp.T @ s + qp.t,
             qp.build_s + time.perf_counter() - t0)
    out.info["lift"] = (S, s)
    return out


def cone_faces(G: np.ndarray) -> np.ndarray:
    """Face matrix F (n_faces, 6) of the cone spanned by the columns of G: {G rho, rho >= 0} =
    {w : F w <= 0} (the contact wrench cone; a convex hull of the generators and the origin)."""
    pts = np.vstack([np.zeros(G.shape[0]), (G / np.linalg.norm(G, axis=0)).T])
    hull = ConvexHull(pts)
    eqs = hull.equations[np.abs(hull.equations[:, -1]) < 1e-9, :-1]
    eqs = eqs / np.linalg.norm(eqs, axis=1, keepdims=True)
    F = np.unique(np.round(eqs, 9), axis=0)
    if np.max(F @ G) > 1e-7:
        raise ValueError("cone faces do not contain the generators")
    return F


class WrenchForm:
    """rho -> contact wrench w for each contact (formulation `wrench`); faces computed once per
    contact in the contact frame, rotated each tick."""

    def __init__(self, d: dict):
        self.nv, self.nr = int(d["nv"]), int(d["n_rho_per_contact"])
        self.contacts = list(d["contacts"])
        self.faces_local, self.G_local = [], []
        for i in range(len(self.contacts)):
            R = d["R"][0][i]
            Ad_T = np.kron(np.eye(2), R.T)
            Gl = Ad_T @ d["G"][0][i]
            self.G_local.append(Gl)
            self.faces_local.append(cone_faces(Gl))
        self.Gp_local = [np.linalg.pinv(G) for G in self.G_local]

    def __call__(self, qp: Qp, d: dict, k: int) -> Qp:
        t0 = time.perf_counter()
        nv, nr, nc = self.nv, self.nr, len(self.contacts)
        rows, var = single_variable_rows(qp.A)
        rho_rows = rows[var >= nv]                     # rho >= 0: replaced by the cone faces
        keep = np.setdiff1d(np.arange(qp.A.shape[0]), rho_rows)
        n = nv + 6 * nc
        M = np.zeros((qp.n, n))                        # rho-space -> y-space for rows: a' = a M
        M[:nv, :nv] = np.eye(nv)
        face_rows = []
        for i in range(nc):
            Ad = np.kron(np.eye(2), d["R"][k][i])
            Gp = self.Gp_local[i] @ Ad.T               # pinv(Ad G_local) = pinv(G_local) Ad^T
            M[nv + nr * i:nv + nr * (i + 1), nv + 6 * i:nv + 6 * (i + 1)] = Gp
            F = np.zeros((self.faces_local[i].shape[0], n))
            F[:, nv + 6 * i:nv + 6 * (i + 1)] = self.faces_local[i] @ Ad.T
            face_rows.append(F)
        A = np.vstack([qp.A[keep] @ M] + face_rows)
        nf = sum(F.shape[0] for F in face_rows)
        l = np.concatenate([qp.l[keep], np.full(nf, -np.inf)])
        u = np.concatenate([qp.u[keep], np.zeros(nf)])
        P = M.T @ qp.P @ M
        out = Qp(0.5 * (P + P.T), M.T @ qp.q, A, l, u, T=qp.T @ M, t=qp.t,
                 build_s=qp.build_s + time.perf_counter() - t0)
        out.info["faces"] = [F.shape[0] for F in face_rows]
        return out


def make_forms(d: dict) -> dict:
    """name -> function(k) -> Qp for every formulation."""
    wf = WrenchForm(d)
    return {
        "full": lambda k: full(d, k),
        "bounds": lambda k: bounds(full(d, k)),
        "elim": lambda k: eliminate_base(bounds(full(d, k))),
        "wrench": lambda k: bounds(wf(full(d, k), d, k)),
        "wrench_elim": lambda k: eliminate_base(bounds(wf(full(d, k), d, k))),
    }

"""QP solver back ends for tools/qp_solvers.py: each `step(qp, first)` solves one tick.

`step` returns (solution, iterations, ok, seconds of update + solve); a back end keeps its
workspace between ticks and warm-starts when the solver can (OSQP, DAQP, ProxQP), as the
controller would. Bounds are passed as bounds where the solver takes them (DAQP, ProxQP dense,
quadprog as rows, piqp), as rows otherwise (OSQP, ProxQP sparse).
"""
from __future__ import annotations

import time

import clarabel
import daqp
import numpy as np
import osqp
import piqp
import proxsuite
import quadprog
import scipy.sparse as sp

from qp_forms import Qp

BIG = 1e20


def _rows_with_bounds(qp: Qp) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A, l, u with the variable bounds appended as identity rows (finite ones only)."""
    if qp.lb is None:
        return qp.A, qp.l, qp.u
    has = np.isfinite(qp.lb) | np.isfinite(qp.ub)
    I = np.eye(qp.n)[has]
    return np.vstack([qp.A, I]), np.concatenate([qp.l, qp.lb[has]]), np.concatenate([qp.u, qp.ub[has]])


def _finite(v: np.ndarray) -> np.ndarray:
    return np.clip(v, -BIG, BIG)


class Pattern:
    """A CSC sparsity pattern fixed at the first matrix (explicit zeros kept), as a sparse
    solver's update needs it; `fits` says whether a later matrix has no nonzero outside it."""

    def __init__(self, M0: np.ndarray):
        self.mask = M0 != 0
        self.cols, self.rows = np.nonzero(self.mask.T)
        indptr = np.zeros(M0.shape[1] + 1, dtype=np.int64)
        np.add.at(indptr, self.cols + 1, 1)
        self.indptr, self.shape = np.cumsum(indptr), M0.shape

    def fits(self, M: np.ndarray) -> bool:
        return M.shape == self.shape and not np.any(M[~self.mask])

    def values(self, M: np.ndarray) -> np.ndarray:
        return M[self.rows, self.cols]

    def csc(self, M: np.ndarray) -> sp.csc_matrix:
        return sp.csc_matrix((self.values(M), self.rows, self.indptr), shape=self.shape)


class Osqp:
    """OSQP 1.1 (sparse ADMM), the controller's settings; the pattern is tick 0's nonzeros."""

    settings = dict(eps_abs=1e-5, eps_rel=1e-5, max_iter=4000, polishing=False, warm_starting=True,
                    verbose=False, adaptive_rho_interval=25, check_termination=10)

    def __init__(self, **override):
        self.s = dict(self.settings, **override)
        self.solver = None
        self.resetups = 0

    def step(self, qp: Qp, first: bool):
        A, l, u = _rows_with_bounds(qp)
        l, u = _finite(l), _finite(u)
        Pu = np.triu(qp.P)
        fits = not first and self.solver is not None and self.pp.fits(Pu) and self.ap.fits(A)
        if fits:
            Px, Ax = self.pp.values(Pu), self.ap.values(A)
        t0 = time.perf_counter()
        if fits:
            self.solver.update(q=qp.q, l=l, u=u, Px=Px, Ax=Ax)
        else:
            if not first:
                self.resetups += 1
            self.pp, self.ap = Pattern(Pu), Pattern(A)
            self.solver = osqp.OSQP()
            self.solver.setup(self.pp.csc(Pu), qp.q, self.ap.csc(A), l, u, **self.s)
        res = self.solver.solve(raise_error=False)
        dt = time.perf_counter() - t0
        return np.array(res.x), int(res.info.iter), res.info.status_val in (1, 2), dt


class Daqp:
    """DAQP 0.11 (dense dual active set), bounds as simple bounds, the workspace reused (its
    active set warm-starts the next tick)."""

    def __init__(self):
        self.model = None

    def step(self, qp: Qp, first: bool):
        lb = qp.lb if qp.lb is not None else np.zeros(0)
        ub = qp.ub if qp.ub is not None else np.zeros(0)
        bu = _finite(np.concatenate([ub, qp.u]))
        bl = _finite(np.concatenate([lb, qp.l]))
        sense = np.zeros(bu.size, dtype=np.int32)
        sense[lb.size:][qp.eq] = 5
        t0 = time.perf_counter()
        if self.model is None:
            self.model = daqp.Model()
            self.model.setup(qp.P, qp.q, qp.A, bu, bl, sense)
        else:
            self.model.update(H=qp.P, f=qp.q, A=qp.A, bupper=bu, blower=bl)
        x, _, flag, info = self.model.solve()
        dt = time.perf_counter() - t0
        return np.array(x), int(info["iterations"]), flag > 0, dt


class ProxDense:
    """ProxQP dense (proxsuite 0.8), box constraints, warm start from the previous result."""

    def __init__(self):
        self.qp = None

    def step(self, qp: Qp, first: bool):
        eq = qp.eq
        Ae, be = qp.A[eq], qp.l[eq]
        C, l, u = qp.A[~eq], _finite(qp.l[~eq]), _finite(qp.u[~eq])
        box = qp.lb is not None
        lb = _finite(qp.lb) if box else None
        ub = _finite(qp.ub) if box else None
        t0 = time.perf_counter()
        if self.qp is None:
            self.qp = proxsuite.proxqp.dense.QP(qp.n, Ae.shape[0], C.shape[0], box)
            self.qp.settings.eps_abs = 1e-5
            self.qp.settings.eps_rel = 0.0
            self.qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
            if box:
                self.qp.init(qp.P, qp.q, Ae, be, C, l, u, lb, ub)
            else:
                self.qp.init(qp.P, qp.q, Ae, be, C, l, u)
        elif box:
            self.qp.update(qp.P, qp.q, Ae, be, C, l, u, lb, ub)
        else:
            self.qp.update(qp.P, qp.q, Ae, be, C, l, u)
        self.qp.solve()
        dt = time.perf_counter() - t0
        r = self.qp.results
        return np.array(r.x), int(r.info.iter), r.info.status == proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED, dt


class ProxSparse:
    """ProxQP sparse, bounds as rows, warm start from the previous result."""

    def __init__(self):
        self.qp = None

    def step(self, qp: Qp, first: bool):
        A, l, u = _rows_with_bounds(qp)
        eq = l == u
        mats = [qp.P, A[eq], A[~eq]]
        if self.qp is None or not all(p.fits(m) for p, m in zip(self.pats, mats)):
            self.qp, self.pats = None, [Pattern(m) for m in mats]
        H, Ae, C = (p.csc(m) for p, m in zip(self.pats, mats))
        be, cl, cu = l[eq], _finite(l[~eq]), _finite(u[~eq])
        t0 = time.perf_counter()
        if self.qp is None:
            self.qp = proxsuite.proxqp.sparse.QP(qp.n, Ae.shape[0], C.shape[0])
            self.qp.settings.eps_abs = 1e-5
            self.qp.settings.eps_rel = 0.0
            self.qp.settings.initial_guess = proxsuite.proxqp.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
            self.qp.init(H, qp.q, Ae, be, C, cl, cu)
        else:
            self.qp.update(H, qp.q, Ae, be, C, cl, cu)
        self.qp.solve()
        dt = time.perf_counter() - t0
        r = self.qp.results
        return np.array(r.x), int(r.info.iter), r.info.status == proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED, dt


class Quadprog:
    """quadprog 0.1.14 (dense Goldfarb-Idnani active set, as TSID's eiquadprog), cold every tick."""

    def step(self, qp: Qp, first: bool):
        A, l, u = _rows_with_bounds(qp)
        eq = l == u
        lo, hi = ~eq & np.isfinite(l), ~eq & np.isfinite(u)
        C = np.vstack([A[eq], A[lo], -A[hi]]).T
        b = np.concatenate([l[eq], l[lo], -u[hi]])
        t0 = time.perf_counter()
        try:
            x, _, _, it, _, _ = quadprog.solve_qp(qp.P, -qp.q, C, b, int(eq.sum()))
            ok = True
        except ValueError:
            x, it, ok = None, np.array([0]), False
        dt = time.perf_counter() - t0
        return x, int(it[0]), ok, dt


class Piqp:
    """piqp 0.6 (proximal interior point), dense or sparse; bounds as bounds; no warm start."""

    def __init__(self, dense: bool):
        self.dense = dense
        self.solver = None

    def step(self, qp: Qp, first: bool):
        eq = qp.eq
        mats = [np.triu(qp.P), qp.A[eq], qp.A[~eq]]
        if self.dense:
            P, Ae, G = (np.asfortranarray(m) for m in (qp.P, qp.A[eq], qp.A[~eq]))
        else:
            if self.solver is None or not all(p.fits(m) for p, m in zip(self.pats, mats)):
                self.solver, self.pats = None, [Pattern(m) for m in mats]
            P, Ae, G = (p.csc(m) for p, m in zip(self.pats, mats))
        be, hl, hu = qp.l[eq], qp.l[~eq], qp.u[~eq]
        if not eq.any():
            Ae, be = None, None
        t0 = time.perf_counter()
        if self.solver is None:
            self.solver = piqp.DenseSolver() if self.dense else piqp.SparseSolver()
            self.solver.settings.eps_abs = 1e-5
            self.solver.settings.eps_rel = 1e-5
            self.solver.setup(P, qp.q, Ae, be, G, hl, hu, qp.lb, qp.ub)
        else:
            self.solver.update(P=P, c=qp.q, A=Ae, b=be, G=G, h_l=hl, h_u=hu, x_l=qp.lb, x_u=qp.ub)
        status = self.solver.solve()
        dt = time.perf_counter() - t0
        r = self.solver.result
        return np.array(r.x), int(r.info.iter), status == piqp.PIQP_SOLVED, dt


def _clarabel(qp: Qp, tol: float | None):
    A, l, u = _rows_with_bounds(qp)
    eq = l == u
    lo, hi = ~eq & np.isfinite(l), ~eq & np.isfinite(u)
    M = sp.csc_matrix(np.vstack([A[eq], A[hi], -A[lo]]))
    b = np.concatenate([l[eq], u[hi], -l[lo]])
    cones = [clarabel.ZeroConeT(int(eq.sum())), clarabel.NonnegativeConeT(int(hi.sum() + lo.sum()))]
    s = clarabel.DefaultSettings()
    s.verbose = False
    if tol is not None:
        s.tol_gap_abs = s.tol_gap_rel = s.tol_feas = s.tol_ktratio = tol
        s.max_iter = 200
    solver = clarabel.DefaultSolver(sp.csc_matrix(np.triu(qp.P)), qp.q, M, b, cones, s)
    return solver.solve()


class Clarabel:
    """Clarabel 0.11 (interior point) at its default tolerances, cold every tick."""

    def step(self, qp: Qp, first: bool):
        t0 = time.perf_counter()
        sol = _clarabel(qp, None)
        dt = time.perf_counter() - t0
        return np.array(sol.x), int(sol.iterations), str(sol.status) == "Solved", dt


def reference_solve(qp: Qp) -> np.ndarray:
    """The exact solution up to rounding: quadprog's dual active set (it ends on the optimal
    active set and solves its KKT system), Clarabel at tolerances 1e-10 if quadprog fails.
    Clarabel alone is not enough: the cost is nearly flat along the internal forces between
    the contacts (only the 1e-6 rho regularisation sets them), so an interior point's 1e-10
    objective gap still leaves joint torques 0.4-6 N m away (measured on the dump)."""
    x, _, ok, _ = Quadprog().step(qp, True)
    if ok:
        return x
    sol = _clarabel(qp, 1e-10)
    if str(sol.status) not in ("Solved", "AlmostSolved"):
        raise RuntimeError(f"reference solve failed: {sol.status}")
    return np.array(sol.x)


class Controller:
    """Not a solve: the controller's own OSQP solution and solve time, as dumped (form `full`)."""

    def step(self, qp: Qp, first: bool):
        if "x_ctrl" not in qp.info:
            return None, 0, False, 0.0
        return qp.info["x_ctrl"], 0, True, qp.info["solve_s_ctrl"]


BACKENDS = {
    "controller": Controller,
    "osqp": Osqp,
    "osqp_ct1": lambda: Osqp(check_termination=1),
    "osqp_1e-3": lambda: Osqp(eps_abs=1e-3, eps_rel=1e-3),
    "osqp_polish": lambda: Osqp(polishing=True),
    "daqp": Daqp,
    "proxqp_dense": ProxDense,
    "proxqp_sparse": ProxSparse,
    "quadprog": Quadprog,
    "piqp_dense": lambda: Piqp(True),
    "piqp_sparse": lambda: Piqp(False),
    "clarabel": Clarabel,
}

"""The static-equilibrium LP of a contact set (Bretl and Lall 2008), solved by HiGHS.

Variables x = [rho (4 per force point, >= 0), c_x, c_y]: the friction-pyramid coefficients of
every contact point (thesis eq. 3.8) and the CoM's ground projection relative to a reference
point r0 (the mean contact position, for conditioning). Static equilibrium (eq. 3.10 with zero
momentum rate) with gravity -m g e_z at the CoM, moments about r0:

    sum_i G_i rho_i            = [0, 0, m g, 0, 0, 0] + [0, 0, 0, m g c_y, -m g c_x, 0]
    f_n,i = sum rho_i / sqrt(1 + mu_i^2) <= max_normal_force_i      (contacts with a limit)

where G_i is the contact's wrench map (escher_core.contact.pyramid.contact_wrench_matrix). The
CoM region is the projection of this polytope on (c_x, c_y); `support(d)` maximizes d . c, one LP
per direction. Only the two objective entries change between directions, so HiGHS restarts from
the previous optimal basis (about 30 us per direction for two feet and a hand on this machine).
"""
from __future__ import annotations

from collections.abc import Sequence

import highspy
import numpy as np

from escher_core.contact.pyramid import PYRAMIDS, contact_wrench_matrix, world_basis
from escher_core.support.contacts import SupportContact, check_contacts, check_mass

GRAVITY = 9.81          # m/s^2, the controller's and the simulator's
_DEFINITE = (highspy.HighsModelStatus.kOptimal, highspy.HighsModelStatus.kInfeasible,
             highspy.HighsModelStatus.kUnbounded, highspy.HighsModelStatus.kUnboundedOrInfeasible)


def _highs() -> highspy.Highs:
    """A quiet HiGHS instance for these small LPs: no presolve (it costs more than it saves at
    50 columns and would discard the basis), primal simplex (a new objective keeps the previous
    basis primal feasible). Measured: 0.18 ms for the first LP, 0.05 ms for the next."""
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("presolve", "off")
    h.setOptionValue("simplex_strategy", 4)
    return h


class EquilibriumLP:
    """One HiGHS model for a contact set; `support(direction)` is one LP.

    contacts: SupportContact sequence; mass kg; pyramid "inner" (the controller's) or "outer".
    """

    # outcomes of support()
    OPTIMAL, INFEASIBLE, UNBOUNDED = "optimal", "infeasible", "unbounded"

    def __init__(self, contacts: Sequence[SupportContact], mass: float, pyramid: str = "inner",
                 gravity: float = GRAVITY):
        if pyramid not in PYRAMIDS:
            raise ValueError(f"unknown friction pyramid {pyramid!r}; accepted: {', '.join(PYRAMIDS)}")
        self.contacts = check_contacts(contacts)
        self.mass = check_mass(mass)
        self.pyramid = pyramid
        self.weight = self.mass * float(gravity)
        self.reference = np.mean([c.position for c in self.contacts], axis=0)
        self.n_rho = 0
        blocks, limit_rows = [], []
        for c in self.contacts:
            g = contact_wrench_matrix(c.points(), world_basis(c.rotation, c.mu, pyramid), self.reference)
            if c.max_normal_force is not None:
                # every basis vector has the normal component 1 / sqrt(1 + mu_eff^2)
                n_comp = float(c.rotation[:, 2] @ world_basis(c.rotation, c.mu, pyramid)[:, 0])
                limit_rows.append((self.n_rho, g.shape[1], n_comp, c.max_normal_force))
            blocks.append(g)
            self.n_rho += g.shape[1]
        n = self.n_rho + 2
        a = np.zeros((6 + len(limit_rows), n))
        a[0:6, :self.n_rho] = np.hstack(blocks)
        a[3, self.n_rho + 1] = -self.weight       # moment x: ... - m g c_y = 0
        a[4, self.n_rho] = self.weight            # moment y: ... + m g c_x = 0
        inf = highspy.kHighsInf
        lower = np.zeros(a.shape[0])
        lower[2] = self.weight
        upper = lower.copy()
        for k, (start, count, n_comp, f_max) in enumerate(limit_rows):
            a[6 + k, start:start + count] = n_comp
            lower[6 + k], upper[6 + k] = -inf, f_max
        self._a = a
        self._build(a, lower, upper)

    def _build(self, a: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> None:
        inf = highspy.kHighsInf
        n = a.shape[1]
        lp = highspy.HighsLp()
        lp.num_col_, lp.num_row_ = n, a.shape[0]
        lp.col_cost_ = np.zeros(n)
        lp.col_lower_ = np.r_[np.zeros(self.n_rho), -inf, -inf]
        lp.col_upper_ = np.full(n, inf)
        lp.row_lower_, lp.row_upper_ = lower, upper
        nz = a != 0.0
        lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
        lp.a_matrix_.start_ = np.r_[0, np.cumsum(nz.sum(axis=0))].astype(np.int32)
        lp.a_matrix_.index_ = np.nonzero(nz.T)[1].astype(np.int32)
        lp.a_matrix_.value_ = a.T[nz.T]
        lp.sense_ = highspy.ObjSense.kMaximize
        h = _highs()
        h.passModel(lp)
        self._h = h
        self._c_idx = np.array([self.n_rho, self.n_rho + 1], dtype=np.int32)
        self.n_lp = 0

    def support(self, direction) -> tuple[str, np.ndarray | None]:
        """Maximize direction . c (c: the CoM's ground projection, m, world x-y).

        Returns (OPTIMAL, c (2,)), (INFEASIBLE, None) when no CoM is in static equilibrium, or
        (UNBOUNDED, None) when the region is unbounded along `direction`."""
        d = np.asarray(direction, dtype=float).reshape(2)
        h = self._h
        h.changeColsCost(2, self._c_idx, d)
        h.run()
        self.n_lp += 1
        status = h.getModelStatus()
        if status not in _DEFINITE:
            # the warm-started primal simplex can stall on a degenerate LP (a direction almost along
            # an edge of two flat feet: status Unknown, seen on recorded standing states): cold start
            h.clearSolver()
            h.run()
            self.n_lp += 1
            status = h.getModelStatus()
        if status == highspy.HighsModelStatus.kOptimal:
            c = np.asarray(h.getSolution().col_value[-2:], dtype=float)
            return self.OPTIMAL, c + self.reference[:2]
        if status == highspy.HighsModelStatus.kUnboundedOrInfeasible:
            # presolve could not tell: a zero objective asks for feasibility alone
            h.changeColsCost(2, self._c_idx, np.zeros(2))
            h.run()
            self.n_lp += 1
            status = (highspy.HighsModelStatus.kUnbounded
                      if h.getModelStatus() == highspy.HighsModelStatus.kOptimal
                      else highspy.HighsModelStatus.kInfeasible)
        if status == highspy.HighsModelStatus.kInfeasible:
            return self.INFEASIBLE, None
        if status == highspy.HighsModelStatus.kUnbounded:
            return self.UNBOUNDED, None
        raise RuntimeError(f"HiGHS could not solve the support LP: {h.modelStatusToString(status)}")

    def forces_at(self, com_xy) -> np.ndarray | None:
        """rho (n_rho,) holding the CoM at com_xy in static equilibrium, or None: a feasibility
        LP with the CoM fixed (a fresh model, so the support LP's basis is kept)."""
        c = np.asarray(com_xy, dtype=float).reshape(2) - self.reference[:2]
        lp = self._h.getLp()
        lp.col_lower_ = np.r_[np.zeros(self.n_rho), c]
        lp.col_upper_ = np.r_[np.full(self.n_rho, highspy.kHighsInf), c]
        lp.col_cost_ = np.zeros(self.n_rho + 2)
        h = _highs()
        h.passModel(lp)
        h.run()
        if h.getModelStatus() != highspy.HighsModelStatus.kOptimal:
            return None
        return np.asarray(h.getSolution().col_value[:self.n_rho], dtype=float)

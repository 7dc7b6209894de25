"""Friction pyramid inscribed in the Coulomb cone (thesis eq. 3.7-3.8, Fig. 3.5 / 4.1).

Convention (docs/architecture.md): a contact frame's z axis is the contact normal, the direction
of the force the surface exerts on the robot; x-y are tangential.  Each contact point carries
N_BASIS = 4 unit basis vectors

    B_m = normalize([+-mu/sqrt(2), +-mu/sqrt(2), 1])      (contact frame)

and the point force is f = sum_m B_m rho_m with rho_m >= 0 (eq. 3.8).  Every basis vector lies
on the cone |f_t| = mu f_n, so any rho >= 0 gives a force inside the cone (inner pyramid); the
largest tangential force the pyramid allows in the worst direction (along x or y) is
mu/sqrt(2) * f_n.

The outer pyramid |f_x|, |f_y| <= mu f_n (circumscribing the cone; TSID's convention) is an
option of the support-region code (`pyramid="outer"`): its edges are the inner pyramid's at
mu * sqrt(2), so it admits up to sqrt(2) times the cone's tangential force along the diagonals.

A contact (a sole or a palm pad) has n_points corner points; its rho vector is ordered point by
point, 4 entries per point: rho = [rho_p0_m0..m3, rho_p1_m0..m3, ...].
"""
from __future__ import annotations

import numpy as np

N_BASIS = 4
PYRAMIDS: tuple[str, ...] = ("inner", "outer")
# tangential directions of the 4 basis vectors: (+,+), (-,+), (-,-), (+,-)
_SIGNS = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])


def check_mu(mu: float) -> float:
    mu = float(mu)
    if not np.isfinite(mu) or mu < 0.0:
        raise ValueError(f"friction coefficient mu must be a finite number >= 0, got {mu!r}")
    return mu


def pyramid_basis(mu: float, pyramid: str = "inner") -> np.ndarray:
    """Basis of the friction pyramid in the contact frame (eq. 3.8): array (3, 4) of unit vectors.

    pyramid: "inner" (inscribed in the cone, the controller's) or "outer" (|f_x|, |f_y| <= mu f_n).
    """
    mu = check_mu(mu)
    if pyramid == "outer":
        mu *= np.sqrt(2.0)
    elif pyramid != "inner":
        raise ValueError(f"unknown friction pyramid {pyramid!r}; accepted: {', '.join(PYRAMIDS)}")
    t = mu / np.sqrt(2.0)
    b = np.empty((3, N_BASIS))
    b[0:2, :] = t * _SIGNS.T
    b[2, :] = 1.0
    return b / np.sqrt(1.0 + mu * mu)


def world_basis(rotation: np.ndarray, mu: float, pyramid: str = "inner") -> np.ndarray:
    """Pyramid basis rotated to the world: R_contact @ B, array (3, 4).

    rotation: (3, 3) orientation of the contact frame in the world.
    """
    r = np.asarray(rotation, dtype=float)
    if r.shape != (3, 3):
        raise ValueError(f"rotation must be a (3, 3) matrix, got shape {r.shape}")
    return r @ pyramid_basis(mu, pyramid)


def point_forces(rho: np.ndarray, basis: np.ndarray) -> np.ndarray:
    """Forces at the contact points from rho (eq. 3.8): (n_points, 3) in the basis' frame.

    rho: (4 * n_points,) ordered point by point; basis: (3, 4) (contact or world frame).
    """
    rho = np.asarray(rho, dtype=float)
    if rho.ndim != 1 or rho.size % N_BASIS:
        raise ValueError(f"rho must be a flat vector of 4 entries per point, got shape {rho.shape}")
    return rho.reshape(-1, N_BASIS) @ basis.T


def contact_wrench_matrix(points: np.ndarray, basis: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Matrix G (6, 4 * n_points) with wrench = G @ rho: [force; moment about `reference`].

    points: (n_points, 3) contact point positions; basis: (3, 4); reference: (3,) point about
    which the moment is taken.  All in one frame (world, or the contact frame).  This is the
    thesis' W_c B mapping of eq. 3.10 / 4.3 for one contact.
    """
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"points must be (n_points, 3), got shape {points.shape}")
    r = points - np.asarray(reference, dtype=float)
    n = points.shape[0]
    g = np.empty((6, N_BASIS * n))
    g[0:3] = np.tile(basis, n)
    # moment of basis vector m at point i: r_i x B_m, columns ordered point by point
    g[3:6] = np.cross(r[:, None, :], basis.T[None, :, :]).reshape(N_BASIS * n, 3).T
    return g


def rho_to_wrench(rho: np.ndarray, points: np.ndarray, basis: np.ndarray,
                  reference: np.ndarray) -> np.ndarray:
    """Net wrench [force (N); moment (N m) about `reference`] of the contact for rho."""
    return contact_wrench_matrix(points, basis, reference) @ np.asarray(rho, dtype=float)

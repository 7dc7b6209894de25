"""The contact wrench cone of a rectangular contact: the friction pyramids of its corners (eq. 3.8)
as linear inequalities on the contact's 6-D wrench (Caron, Pham, Nakamura 2015, "Stability of
surface contacts for humanoid robots: closed-form formulae of the contact wrench cone for
rectangular support areas").

The wrenches a contact can exert with its inner pyramids,

    { w = G rho : rho >= 0 }          G = contact_wrench_matrix(points, pyramid_basis(mu), 0)

(w = [force; moment about the contact frame origin], contact frame), are exactly

    { w : H w <= 0 }                  H = wrench_cone_faces(points, mu), 16 rows

so a QP may take the contact's wrench as its variable instead of its 16 rho (the momentum
controller does: control/qp.py). The inner pyramid's 4 generators at a corner, [+-t, +-t, 1] with
t = mu / sqrt(2), span the square pyramid |f_x|, |f_y| <= t f_z, which is the pyramid of Caron's
formula at friction t. With X, Y the half lengths of the rectangle and tau the moment about its
centre:

    |f_x| <= t f_z, |f_y| <= t f_z                               (sliding)
    |tau_x| <= Y f_z, |tau_y| <= X f_z                           (centre of pressure in the sole)
    -t (X + Y) f_z + |Y f_x - t tau_x| + |X f_y - t tau_y| <= tau_z
    tau_z <= t (X + Y) f_z - |Y f_x + t tau_x| - |X f_y + t tau_y|   (yaw)

Since every generator has normal part 1 / sqrt(1 + mu^2), sum(rho) = sqrt(1 + mu^2) f_z for every
rho giving w: a bound on sum(rho) is a bound on f_z.
"""
from __future__ import annotations

import numpy as np

from escher_core.contact.pyramid import check_mu

N_FACES = 16


def rectangle(points: np.ndarray) -> tuple[np.ndarray, float, float]:
    """(centre (3,), X, Y) of 4 corner points forming an axis-aligned rectangle in the frame's
    x-y plane (m); ValueError for any other point set."""
    p = np.asarray(points, dtype=float)
    if p.shape != (4, 3):
        raise ValueError(f"a rectangular contact has 4 corner points (4, 3), got shape {p.shape}")
    centre = p.mean(axis=0)
    X, Y = 0.5 * np.ptp(p[:, 0]), 0.5 * np.ptp(p[:, 1])
    corners = {(sx, sy) for sx in (-1, 1) for sy in (-1, 1)}
    found = {(int(np.sign(x - centre[0])), int(np.sign(y - centre[1]))) for x, y in p[:, :2]}
    d = np.abs(p[:, :2] - centre[:2])
    if (np.any(np.abs(p[:, 2]) > 1e-9) or found != corners or X <= 0.0 or Y <= 0.0
            or not np.allclose(d, [X, Y], atol=1e-9)):
        raise ValueError("contact points must be the 4 corners of a rectangle in the frame's x-y plane, "
                         f"aligned with its axes; got {p.tolist()}")
    return centre, float(X), float(Y)


def wrench_cone_faces(points: np.ndarray, mu: float) -> np.ndarray:
    """H (16, 6) with {G rho : rho >= 0} = {w : H w <= 0} for the inner pyramids of friction `mu`
    at the 4 corner `points` (contact frame, m); w = [force (N); moment about the frame origin (N m)]."""
    centre, X, Y = rectangle(points)
    t = check_mu(mu) / np.sqrt(2.0)
    # rows on [f; tau] with tau the moment about the centre
    H = np.zeros((N_FACES, 6))
    FX, FY, FZ, TX, TY, TZ = range(6)
    for i, s in enumerate((1.0, -1.0)):
        H[i, [FX, FZ]] = s, -t
        H[2 + i, [FY, FZ]] = s, -t
        H[4 + i, [TX, FZ]] = s, -Y
        H[6 + i, [TY, FZ]] = s, -X
    row = 8
    for s1 in (1.0, -1.0):
        for s2 in (1.0, -1.0):
            # tau_z >= tau_min and tau_z <= tau_max, one row per sign pair of the absolute values
            H[row] = [s1 * Y, s2 * X, -t * (X + Y), -s1 * t, -s2 * t, -1.0]
            H[row + 1] = [s1 * Y, s2 * X, -t * (X + Y), s1 * t, s2 * t, 1.0]
            row += 2
    # tau = m - c x f (moment about the centre from the one about the origin), c = (cx, cy, 0)
    cx, cy = centre[0], centre[1]
    K = np.eye(6)
    K[TX, FZ], K[TY, FZ] = -cy, cx
    K[TZ, FX], K[TZ, FY] = cy, -cx
    H = H @ K
    return H / np.linalg.norm(H, axis=1, keepdims=True)

"""An independent check of the support region for the tests: the static-equilibrium LP written
with per-point forces and the friction pyramid as inequalities (H-form), solved by scipy's
linprog, one LP per direction (the brute force of issue 14) or with the CoM fixed.

Variables: f (3 per force point, world), c_x, c_y. Equilibrium: sum f = (0, 0, m g); sum p x f +
c x (0, 0, -m g) = 0 (x, y rows; the z row too). Pyramid per point, contact frame (R^T f):
|t_x|, |t_y| <= k f_n with k = mu / sqrt(2) (inner) or mu (outer); normal limit per contact.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

G = 9.81


def _rows(contacts, mass, pyramid):
    pts, rots, ks, owners = [], [], [], []
    for i, c in enumerate(contacts):
        for p in c.points():
            pts.append(p)
            rots.append(c.rotation)
            ks.append(c.mu / np.sqrt(2.0) if pyramid == "inner" else c.mu)
            owners.append(i)
    n = 3 * len(pts) + 2
    a_eq = np.zeros((6, n))
    for j, p in enumerate(pts):
        a_eq[0:3, 3 * j:3 * j + 3] = np.eye(3)
        px = np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])
        a_eq[3:6, 3 * j:3 * j + 3] = px
    w = mass * G
    a_eq[3, n - 1] = -w        # c x (0, 0, -w) = (-w c_y, w c_x, 0)
    a_eq[4, n - 2] = w
    b_eq = np.array([0, 0, w, 0, 0, 0.0])
    a_ub, b_ub = [], []
    for j, (r, k) in enumerate(zip(rots, ks)):
        for axis in (0, 1):
            for s in (1.0, -1.0):
                row = np.zeros(n)
                row[3 * j:3 * j + 3] = s * r[:, axis] - k * r[:, 2]
                a_ub.append(row)
                b_ub.append(0.0)
        row = np.zeros(n)
        row[3 * j:3 * j + 3] = -r[:, 2]          # f_n >= 0
        a_ub.append(row)
        b_ub.append(0.0)
    for i, c in enumerate(contacts):
        if c.max_normal_force is not None:
            row = np.zeros(n)
            for j, o in enumerate(owners):
                if o == i:
                    row[3 * j:3 * j + 3] = rots[j][:, 2]
            a_ub.append(row)
            b_ub.append(c.max_normal_force)
    return a_eq, b_eq, np.array(a_ub), np.array(b_ub), n


def support_points(contacts, mass, pyramid="inner", n_dir=360):
    """(directions (n_dir, 2), support points (n_dir, 2)) from one linprog per direction."""
    a_eq, b_eq, a_ub, b_ub, n = _rows(contacts, mass, pyramid)
    bounds = [(None, None)] * n
    dirs, pts = [], []
    for th in np.linspace(0, 2 * np.pi, n_dir, endpoint=False):
        d = np.array([np.cos(th), np.sin(th)])
        cost = np.zeros(n)
        cost[-2:] = -d
        r = linprog(cost, A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=b_eq, bounds=bounds, method="highs")
        assert r.status == 0, f"brute-force LP failed in direction {d}: {r.message}"
        dirs.append(d)
        pts.append(r.x[-2:])
    return np.array(dirs), np.array(pts)


def feasible_at(contacts, mass, com_xy, pyramid="inner") -> bool:
    """Whether contact forces exist holding the CoM at com_xy (a linprog with the CoM fixed)."""
    a_eq, b_eq, a_ub, b_ub, n = _rows(contacts, mass, pyramid)
    bounds = [(None, None)] * (n - 2) + [(com_xy[0], com_xy[0]), (com_xy[1], com_xy[1])]
    r = linprog(np.zeros(n), A_ub=a_ub, b_ub=b_ub, A_eq=a_eq, b_eq=b_eq, bounds=bounds, method="highs")
    return r.status == 0

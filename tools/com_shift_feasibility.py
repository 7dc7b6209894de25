"""Static feasibility of the thesis 4.4 CoM shift (0.3 m forward with the right palm on a support).

    .venv/bin/python tools/com_shift_feasibility.py            # both scenes, the numbers of the report
    .venv/bin/python tools/com_shift_feasibility.py --posture  # also print HAND_ON_TABLE for model/postures.py

Pinocchio only (no simulation).  For a posture the static equilibrium is

    g(q) = sum_c J_c(q)^T f_c + [0; tau]        (eq. 4.1 with qdd = 0, v = 0)

with point forces f at the 4 corners of each sole and of the palm pad, inside the inner friction
pyramid (|f_x|, |f_y| <= mu/sqrt(2) f_z, the controller's convention, escher_core/contact/pyramid.py).
Two force distributions are evaluated:

- "best": the linear program  min t  s.t. |tau_j| <= t tau_max_j  (URDF effort limits): t <= 1
  means the posture CAN be held within every joint torque limit;
- "controller": the distribution the momentum controller picks at rest, min sum(rho^2) over the
  pyramid basis (its lambda_rho regularisation; the floating-base rows fix the net wrench), with
  the hand's sum(rho) capped at limits.hand_max_force.  Its t shows how close the controller's
  unconstrained choice comes to the limits (the QP then enforces them as constraints).

Postures are solved by inverse kinematics with hard tasks (soles at the nominal-stance place, pelvis
upright, palm pose, CoM) and a weighted joint reference (KKT step, joint limits clamped).

Scenes: the box scene (config/scenario_box.yaml, HAND_ON_BOX) and the table scene
(config/scenario_table.yaml, HAND_ON_TABLE).
"""
from __future__ import annotations

import argparse

import numpy as np
import osqp
import pinocchio as pin
import scipy.sparse as sp
from scipy.optimize import linprog

from escher_core import paths
from escher_core.model import names
from escher_core.model.postures import HAND_ON_BOX, NOMINAL_STANCE, arm_posture

MODEL = pin.buildModelFromUrdf(str(paths.robot_description("escher.urdf")), pin.JointModelFreeFlyer())
DATA = MODEL.createData()
JOINTS = [MODEL.names[i] for i in range(2, MODEL.njoints)]          # Pinocchio order
L_SOLE, R_SOLE = names.CONTACT_FRAMES["left_foot"], names.CONTACT_FRAMES["right_foot"]
PALM, PELVIS = names.CONTACT_FRAMES["right_hand"], names.BASE_FRAME
FID = {n: MODEL.getFrameId(n) for n in (L_SOLE, R_SOLE, PALM, PELVIS)}
TAU_MAX = MODEL.effortLimit[6:]
LO, HI = MODEL.lowerPositionLimit[7:], MODEL.upperPositionLimit[7:]
WEIGHT = pin.computeTotalMass(MODEL) * 9.81                         # N
SOLE_HALF = (0.11, 0.06)                                           # m, sole half length/width (URDF)
PAD_HALF = (0.04, 0.04)                                            # m, palm pad half sizes (URDF)
MU_FOOT, MU_HAND = 0.8, 0.2                 # controller defaults, config/momentum_controller.yaml
_LEG = ("hip", "knee", "ankle")


def _corners(h):
    return np.array([[sx * h[0], sy * h[1], 0.0] for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))])


def q_of(posture: dict, base=(0.0, 0.0, 1.0)) -> np.ndarray:
    q = pin.neutral(MODEL)
    q[:3] = base
    q[7:] = [posture[n] for n in JOINTS]
    return q


def place(q: np.ndarray) -> np.ndarray:
    """Lower the robot so that the lowest sole is on z = 0 (what EscherWorld.reset does)."""
    pin.framesForwardKinematics(MODEL, DATA, q)
    q = q.copy()
    q[2] -= min(DATA.oMf[FID[s]].translation[2] for s in (L_SOLE, R_SOLE))
    return q


def posture_of(q: np.ndarray) -> dict:
    return {n: float(q[7 + i]) for i, n in enumerate(JOINTS)}


Q_NOMINAL = place(q_of(NOMINAL_STANCE, (0.0, 0.0, 1.0)))
pin.framesForwardKinematics(MODEL, DATA, Q_NOMINAL)
SOLES = {s: DATA.oMf[FID[s]].copy() for s in (L_SOLE, R_SOLE)}
TOE_X = SOLES[L_SOLE].translation[0] + SOLE_HALF[0]                # m, front edge of the soles


def joint_weights(held: float = 100.0, free: float = 1e-3) -> np.ndarray:
    """Joint-reference weights: legs and right arm free, torso, head and left arm held."""
    w = np.full(len(JOINTS), held)
    for i, n in enumerate(JOINTS):
        if any(k in n for k in _LEG) or (n.startswith("r_") and "finger" not in n and "thumb" not in n):
            w[i] = free
    return w


def ik(ref: dict, palm=None, com=(None, None, None), weights=None, q_init=None, iters=400):
    """Soles at the nominal-stance place, pelvis upright, r_palm flat (z up, yaw 0) at `palm`
    (None: free), CoM components that are not None at their value; nearest (weighted) to `ref`.
    Returns (q, com, worst task residual)."""
    q = place(q_of(ref)) if q_init is None else q_init.copy()
    qref = q_of(ref)[7:]
    w = np.concatenate([np.full(6, 1e-3), np.ones(len(JOINTS)) if weights is None else weights])
    for _ in range(iters):
        pin.computeJointJacobians(MODEL, DATA, q)
        pin.updateFramePlacements(MODEL, DATA)
        c = pin.centerOfMass(MODEL, DATA, q)
        Jc = pin.jacobianCenterOfMass(MODEL, DATA, q)
        rows, errs = [], []
        for s in (L_SOLE, R_SOLE):
            rows.append(pin.getFrameJacobian(MODEL, DATA, FID[s], pin.LOCAL))
            errs.append(pin.log6(DATA.oMf[FID[s]].actInv(SOLES[s])).vector)
        if palm is not None:
            rows.append(pin.getFrameJacobian(MODEL, DATA, FID[PALM], pin.LOCAL))
            errs.append(pin.log6(DATA.oMf[FID[PALM]].actInv(pin.SE3(np.eye(3), np.asarray(palm)))).vector)
        rows.append(pin.getFrameJacobian(MODEL, DATA, FID[PELVIS], pin.LOCAL)[3:])
        errs.append(pin.log3(DATA.oMf[FID[PELVIS]].rotation.T))
        for k in range(3):
            if com[k] is not None:
                rows.append(Jc[k:k + 1])
                errs.append(np.array([com[k] - c[k]]))
        J, e = np.vstack(rows), np.concatenate(errs)
        res = np.abs(e).max()
        e = e * min(1.0, 0.05 / max(res, 1e-12))
        target = np.concatenate([np.zeros(6), 0.2 * (qref - q[7:])])
        n, m = MODEL.nv, J.shape[0]
        K = np.block([[np.diag(w), J.T], [J, -1e-8 * np.eye(m)]])
        dq = np.linalg.solve(K, np.concatenate([w * target, e]))[:n]
        q = pin.integrate(MODEL, q, dq)
        q[7:] = np.clip(q[7:], LO, HI)
    return q, pin.centerOfMass(MODEL, DATA, q).copy(), res


def _contact_columns(q, mu_hand):
    """Per contact point: the (3, nv) point Jacobian (world) and the owner."""
    pin.computeJointJacobians(MODEL, DATA, q)
    pin.updateFramePlacements(MODEL, DATA)
    out = []
    for s, half, mu in ((L_SOLE, SOLE_HALF, MU_FOOT), (R_SOLE, SOLE_HALF, MU_FOOT),
                        (PALM, PAD_HALF, mu_hand)):
        M = DATA.oMf[FID[s]]
        Jf = pin.getFrameJacobian(MODEL, DATA, FID[s], pin.LOCAL_WORLD_ALIGNED)
        for p in _corners(half):
            r = M.rotation @ p
            out.append((s, mu, M.rotation, Jf[:3] - pin.skew(r) @ Jf[3:]))
    return out


def best_statics(q, mu_hand=MU_HAND, fmax_hand=np.inf):
    """LP: min t s.t. |tau_j| <= t tau_max_j.  Returns (t, hand force world (3,), tau) or None."""
    g = pin.computeGeneralizedGravity(MODEL, DATA, q)
    cols = _contact_columns(q, mu_hand)
    nf = 3 * len(cols)
    JT = np.hstack([c[3].T for c in cols])
    A_ub, b_ub = [np.hstack([-JT[6:], -TAU_MAX[:, None]]), np.hstack([JT[6:], -TAU_MAX[:, None]])], [-g[6:], g[6:]]
    hand = np.zeros(nf + 1)
    for k, (s, mu, R, _) in enumerate(cols):   # contact normals are world z (flat feet, flat palm)
        for ax in (0, 1):
            for sgn in (1.0, -1.0):
                row = np.zeros(nf + 1)
                row[3 * k + ax], row[3 * k + 2] = sgn, -mu / np.sqrt(2.0)
                A_ub.append(row[None]); b_ub.append([0.0])
        if s == PALM:
            hand[3 * k + 2] = 1.0
    A_ub.append(hand[None]); b_ub.append([fmax_hand if np.isfinite(fmax_hand) else 1e6])
    c = np.zeros(nf + 1); c[-1] = 1.0
    bounds = [(0.0, None) if i % 3 == 2 else (None, None) for i in range(nf)] + [(0.0, None)]
    r = linprog(c, A_ub=np.vstack(A_ub), b_ub=np.concatenate([np.atleast_1d(b) for b in b_ub]),
                A_eq=np.hstack([JT[:6], np.zeros((6, 1))]), b_eq=g[:6], bounds=bounds, method="highs")
    if r.status != 0:
        return None
    f = r.x[:nf].reshape(-1, 3)
    return r.x[-1], f[8:].sum(0), g[6:] - JT[6:] @ r.x[:nf]


def controller_statics(q, mu_hand=MU_HAND, fmax_hand=150.0):
    """min sum(rho^2) over the inner-pyramid basis (eq. 3.8), hand sum(rho) <= fmax_hand.
    Returns (t = max |tau|/tau_max, hand force world (3,), tau) or None."""
    g = pin.computeGeneralizedGravity(MODEL, DATA, q)
    cols, is_hand, basis = [], [], []
    for s, mu, R, Jp in _contact_columns(q, mu_hand):
        t = mu / np.sqrt(2.0)
        for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
            b = R @ (np.array([sx * t, sy * t, 1.0]) / np.sqrt(1.0 + mu * mu))
            cols.append(Jp.T @ b); is_hand.append(s == PALM); basis.append(b)
    JB = np.array(cols).T
    n = JB.shape[1]
    hand = np.array(is_hand, float)
    A = sp.csc_matrix(np.vstack([JB[:6], np.eye(n), hand[None]]))
    lo = np.concatenate([g[:6], np.zeros(n), [0.0]])
    hi = np.concatenate([g[:6], np.full(n, np.inf), [fmax_hand]])
    solver = osqp.OSQP()
    solver.setup(sp.csc_matrix(np.eye(n)), np.zeros(n), A, lo, hi, verbose=False,
                 eps_abs=1e-8, eps_rel=1e-8, max_iter=50000)
    r = solver.solve()
    if r.info.status not in ("solved", "solved inaccurate"):
        return None
    tau = g[6:] - JB[6:] @ r.x
    fh = (np.array(basis) * (r.x * hand)[:, None]).sum(0)
    return float(np.max(np.abs(tau) / TAU_MAX)), fh, tau


def _worst(tau, k=3):
    ratio = np.abs(tau) / TAU_MAX
    return ", ".join(f"{JOINTS[i]} {tau[i]:+.1f}/{TAU_MAX[i]:.0f} N m" for i in np.argsort(-ratio)[:k])


def _palm_moment_need(com_x, palm_x, cop_x=TOE_X):
    """Vertical palm force for the moment balance about the line x = cop_x (foot CoP there); 0 while
    the CoM is behind that line (the feet alone can hold it)."""
    return max(0.0, WEIGHT * (com_x - cop_x) / (palm_x - cop_x))


# ---------------------------------------------------------------- the table scene (design)
TABLE_PALM = (0.66, -0.11, 0.72)     # m, palm pad centre on the table top (scenario_table.yaml)
TABLE_START_COM = (0.042, 0.0, 0.76)  # m, CoM of HAND_ON_TABLE (0.03 m ahead of NOMINAL_STANCE's)
# m, thesis 4.4 shift forward, and the rise the test reaches (it commands 0.14 m, the CoM settles
# ~7 mm low); the rise keeps the shoulder-palm distance, so the arm ends nearly straight
COM_SHIFT = (0.30, 0.0, 0.13)
TABLE_HAND_MAX_FORCE = 320.0          # N, the test's limits.hand_max_force (see its comment)
START_REF = {**NOMINAL_STANCE, **arm_posture("right", -1.39, 0.05, -0.35, -0.54),
             "r_wrist_yaw": -0.34, "torso_pitch": 0.70, "torso_yaw": 0.30}


def table_start():
    q, c, res = ik(START_REF, palm=TABLE_PALM, com=TABLE_START_COM, weights=joint_weights(100.0, 1.0))
    return q, c, res


def table_path(q0, c0, steps=(0.25, 0.5, 0.75, 1.0)):
    c0 = c0.copy()
    out = []
    for s in steps:
        com = tuple(c0[k] + s * COM_SHIFT[k] for k in range(3))
        q, c, res = ik(posture_of(q0), palm=TABLE_PALM, com=com, weights=joint_weights(), q_init=q0)
        out.append((s, q, c, res))
        q0 = q
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--posture", action="store_true", help="print HAND_ON_TABLE (4 decimals)")
    args = ap.parse_args()
    print(f"robot weight {WEIGHT:.1f} N, toe line x = {TOE_X:.3f} m, nominal CoM x = "
          f"{pin.centerOfMass(MODEL, DATA, Q_NOMINAL)[0]:.3f} m")

    print("\n== box scene (palm at (0.42, -0.30, 1.20), HAND_ON_BOX)")
    q0, c0, _ = ik(HAND_ON_BOX, palm=(0.42, -0.30, 1.20), com=(None, None, None))
    print(f"start CoM x {c0[0]:.3f} m")
    q = q0
    for dx in (0.05, 0.10, 0.15, 0.20, 0.25, 0.30):       # continuation: each solve starts from the last
        need = _palm_moment_need(c0[0] + dx, 0.42)
        q, c, res = ik(posture_of(q), palm=(0.42, -0.30, 1.20), com=(c0[0] + dx, c0[1], c0[2]),
                       weights=joint_weights(), q_init=q)
        line = f"  +{dx:.2f} m: vertical palm force for the moment about the toes {need:.0f} N; "
        if res > 1e-3:
            print(line + f"posture unreachable (IK residual {res:.3f}, elbow "
                  f"{q[7 + JOINTS.index('r_elbow_pitch')]:+.2f} rad)")
            break
        b = best_statics(q)
        line += "best distribution: " + ("infeasible" if b is None else
                                         f"t {b[0]:.2f}, palm F_z {b[1][2]:.0f} N, worst {_worst(b[2])}")
        print(line)

    print("\n== table scene (palm at %s, HAND_ON_TABLE)" % (TABLE_PALM,))
    q0, c0, res = table_start()
    print(f"start posture IK residual {res:.1e}, base {q0[:3].round(3)}, CoM {c0.round(3)}")
    if args.posture:
        print("HAND_ON_TABLE = {")
        for n in JOINTS:
            print(f'    "{n}": {q0[7 + JOINTS.index(n)]:.4f},')
        print("}")
    c1x = c0[0] + COM_SHIFT[0]
    need = _palm_moment_need(c1x, TABLE_PALM[0])
    need_in = _palm_moment_need(c1x, TABLE_PALM[0], TOE_X - 0.02)
    print(f"end CoM x {c1x:.3f} m: vertical palm force for the moment about the toes {need:.0f} N, "
          f"with the foot CoP 0.02 m behind the toes {need_in:.0f} N")
    elbow = JOINTS.index("r_elbow_pitch")
    for s, q, c, res in table_path(q0, c0):
        b = best_statics(q)
        k = controller_statics(q, fmax_hand=TABLE_HAND_MAX_FORCE)
        print(f"  s {s:.2f}: IK residual {res:.1e}, elbow {q[7 + elbow]:+.2f} rad | best t {b[0]:.2f} "
              f"F_z {b[1][2]:.0f} N | controller (hand_max_force {TABLE_HAND_MAX_FORCE:.0f} N) t {k[0]:.2f} "
              f"F_z {k[1][2]:.0f} N, "
              f"worst {_worst(k[2], 2)}")


if __name__ == "__main__":
    main()

"""One QP tick of the momentum controller (qp.py through controller.step), checked against
independently computed physics (thesis eq. 3.8, 3.11-3.13, 4.1, 4.3-4.4)."""
import numpy as np
import pytest

from escher_core.contact import pyramid as pyr

from .helpers import controller_on_box


def _contact_forces(ctrl, res):
    """World point forces (4, 3) and points (4, 3) per contact, from rho (eq. 3.8)."""
    m = ctrl.model
    out = {}
    for c, rho in res.rho.items():
        _, R = m.contact_pose[c]
        out[c] = (pyr.point_forces(rho, pyr.world_basis(R, ctrl.contacts[c].mu)), m.contact_points_world(c))
    return out


def test_solution_satisfies_floating_base_dynamics_and_limits(box_state):
    ctrl = controller_on_box(box_state)
    q, v, t = box_state
    res = ctrl.step(q, v, t)
    assert not res.fallback and res.qp_status == "solved"
    m = ctrl.model
    m.update(q, v)
    gen = m.M @ res.qdd + m.h
    for c, (f, pts) in _contact_forces(ctrl, res).items():
        for fi, pi in zip(f, pts):
            # point Jacobian from the frame Jacobian: J_p = J_lin - [p - o]x J_ang
            o, _ = m.contact_pose[c]
            J = m.contact_J[c]
            r = pi - o
            Jp = J[:3] - np.cross(r, J[3:].T).T
            gen -= Jp.T @ fi
    assert np.max(np.abs(gen[:6])) < 0.02, "floating-base rows of eq. 4.1 not satisfied"
    np.testing.assert_allclose(gen[6:], res.tau, atol=0.02)
    assert np.all(np.abs(res.tau) <= m.effort_limits + 1e-9)
    assert all(np.all(rho >= -1e-6) for rho in res.rho.values())              # eq. 4.4
    for c, rho in res.rho.items():      # the QP's wrench is one of rho >= 0 (eq. 3.8): inside its cone
        np.testing.assert_allclose(res.wrench_maps[c] @ rho, res.wrenches[c], atol=1e-6)
    # eq. 3.11: joint limits over the horizon
    T = ctrl.config.limits.joint_horizon
    qT = q[7:] + T * v[6:] + 0.5 * T * T * res.qdd[6:]
    assert np.all(qT >= m.lower_limits - 1e-4) and np.all(qT <= m.upper_limits + 1e-4)
    # centroidal dynamics eq. 4.3: total contact force + gravity = linear momentum rate
    ftot = sum(f.sum(0) for f, _ in _contact_forces(ctrl, res).values())
    ldot = m.A[:3] @ res.qdd + m.Adot_v[:3]
    np.testing.assert_allclose(ldot, ftot + m.mass * m.gravity, atol=0.05)
    assert res.max_violation <= ctrl.config.qp.max_violation


def test_hand_force_respects_availability_max_force_and_friction(box_state):
    q, v, t = box_state
    # loading weight 0.2: at most 0.2 * 150 N on the hand whatever the setpoint asks
    ctrl = controller_on_box(box_state, hand_weight=0.2)
    ctrl.set_hand_wrench("right_hand", [0.0, 0.0, 100.0])
    res = ctrl.step(q, v, t)
    assert not res.fallback
    f = _contact_forces(ctrl, res)["right_hand"][0].sum(0)
    assert np.linalg.norm(f) <= 0.2 * 150.0 + 0.05
    # pushed to the bound: sum(rho) = 30 N of unit vectors, each with normal part 1/sqrt(1+mu^2)
    assert res.wrenches["right_hand"][2] == pytest.approx(30.0 / np.sqrt(1 + 0.2**2), abs=0.05)
    # full weight, 300 N asked: the 150 N hand limit holds
    ctrl = controller_on_box(box_state)
    ctrl.set_hand_wrench("right_hand", [0.0, 0.0, 300.0])
    res = ctrl.step(q, v, t)
    assert np.linalg.norm(_contact_forces(ctrl, res)["right_hand"][0].sum(0)) <= 150.0 + 0.05
    # mu 0.2, 20 N tangential asked on 30 N normal: commanded F_T stays inside 0.2 F_N
    ctrl = controller_on_box(box_state)
    ctrl.set_friction("right_hand", 0.2)
    ctrl.set_hand_wrench("right_hand", [20.0, 0.0, 30.0])
    res = ctrl.step(q, v, t)
    w = res.wrenches["right_hand"]
    assert np.hypot(w[0], w[1]) <= 0.2 * w[2] + 1e-6
    assert w[0] == pytest.approx(0.2 / np.sqrt(2) * w[2], rel=0.02)    # inner pyramid edge along x
    # the same request at mu 1.2 (x-edge of the pyramid 0.85 F_N = 25 N) is met
    ctrl.set_friction("right_hand", 1.2)
    for _ in range(3):
        res = ctrl.step(q, v, t)
    assert res.wrenches["right_hand"][0] == pytest.approx(20.0, abs=0.5)

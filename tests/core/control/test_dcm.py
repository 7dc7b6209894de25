"""DcmTask and its CoM reference (tasks/dcm.py): the VRP gives the commanded DCM rate (eq. 3.2-3.5)."""
import numpy as np
import pytest

from escher_core.control.tasks import DcmTask, QpLayout, TaskContext
from escher_core.control.tasks.dcm import ComTrajectory
from escher_core.dcm import dcm, omega, vrp
from escher_core.model.names import FEET

from .helpers import context, solve_rows


def test_activate_holds_the_com_at_the_pendulum_frequency_over_the_feet(model, config, box_state):
    q, v, t = box_state
    ctx = context(model, config, q, v, t=t)
    task = DcmTask()
    task.activate(ctx)
    feet_z = np.mean([model.contact_pose[f][0][2] for f in FEET])
    assert task.omega == pytest.approx(omega(model.com[2] - feet_z))
    np.testing.assert_array_equal(task.reference(t + 5.0)[0], model.com)
    config.set("dcm.omega", 2.5)
    task.activate(ctx)
    assert task.omega == 2.5


@pytest.mark.parametrize("omega_dot", [0.0, 0.4])
def test_task_vrp_gives_the_commanded_dcm_rate(model, config, moving_state, omega_dot):
    ctx = context(model, config, *moving_state)
    task = DcmTask()
    task.activate(ctx)
    task.omega_dot = omega_dot
    ref = model.com + [0.05, -0.02, 0.03]
    task.reference = ComTrajectory(ref)
    term = task.term(ctx)
    w = task.omega
    xi = dcm(model.com, model.vcom, w)
    k = np.array([config.dcm.k_xi, config.dcm.k_xi, config.dcm.k_xi_z])
    xi_dot_des = -k * (xi - ref)
    # eq. 3.5 with the task's VRP reproduces the commanded DCM rate
    np.testing.assert_allclose((w - omega_dot / w) * (xi - task.r_vrp), xi_dot_des, atol=1e-12)
    # eq. 3.4: the momentum rate asked of the QP pushes the CoM away from that VRP
    np.testing.assert_allclose(vrp(model.com, task.ldot_des, model.mass, w, omega_dot), task.r_vrp, atol=1e-12)
    qdd = solve_rows(term, ctx.layout.nx)[:model.nv]
    np.testing.assert_allclose(model.A[0:3] @ qdd + model.Adot_v[0:3], task.ldot_des, atol=1e-7)
    assert term.weight == config.weights.momentum_linear


class PointMass:
    """The point-mass (LIP) dynamics the DCM law is designed for: m cdd = ldot (eq. 3.2)."""

    def __init__(self, com, mass=77.0):
        self.com, self.vcom, self.mass = np.asarray(com, float), np.zeros(3), mass
        self.A = np.zeros((6, 44))
        self.A[0:3, 0:3] = mass * np.eye(3)
        self.Adot_v = np.zeros(6)


def test_closed_loop_dcm_law_converges_to_the_reference(config):
    m = PointMass([0.05, -0.03, 0.95])
    task = DcmTask()
    task.omega = 3.2
    task.reference = ComTrajectory(np.array([0.0, 0.0, 1.0]))
    task.move_to([0.3, 0.0, 1.0], 0.0, 3.0)
    dt = 1e-3
    for k in range(6000):
        task.term(TaskContext(m, QpLayout(44, ("left_foot",)), k * dt, config, {}))
        m.vcom = m.vcom + dt * task.ldot_des / m.mass
        m.com = m.com + dt * m.vcom
    np.testing.assert_allclose(m.com, [0.3, 0.0, 1.0], atol=1e-3)
    np.testing.assert_allclose(m.vcom, 0.0, atol=1e-3)


def test_min_jerk_reference_and_bad_input():
    tr = ComTrajectory(np.zeros(3))
    tr.move_to([0.3, 0, 0], 1.0, 2.0, np.zeros(3))
    p, v, a = tr(1.0)
    np.testing.assert_allclose([p[0], v[0], a[0]], 0.0, atol=1e-12)
    p, v, a = tr(2.0)
    assert p[0] == pytest.approx(0.15) and v[0] == pytest.approx(1.875 * 0.3 / 2.0)
    p, v, a = tr(3.5)
    assert p[0] == pytest.approx(0.3) and v[0] == 0.0
    with pytest.raises(ValueError, match="duration"):
        tr.move_to([0, 0, 0], 0.0, -1.0, np.zeros(3))
    with pytest.raises(ValueError, match="3 finite"):
        tr.move_to([0, 0], 0.0, 1.0, np.zeros(3))
    with pytest.raises(RuntimeError, match="not active"):
        DcmTask().move_to([0, 0, 1], 0.0, 1.0)

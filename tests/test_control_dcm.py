"""Time-varying DCM / VRP relations of the momentum task (thesis eq. 3.2-3.5)."""
import numpy as np
import pytest

from escher_core.control.tasks.base import QpLayout
from escher_core.control.tasks.dcm import ComTrajectory, DcmTask, dcm, vrp


class _Model:
    """The few model quantities the DCM task reads."""

    def __init__(self, com, vcom, mass=77.0):
        self.com, self.vcom, self.mass = np.asarray(com, float), np.asarray(vcom, float), mass
        self.A = np.zeros((6, 44))
        self.A[0:3, 0:3] = mass * np.eye(3)
        self.Adot_v = np.zeros(6)


def test_dcm_and_vrp_definitions():
    c, cd, w = np.array([0.1, 0.0, 1.0]), np.array([0.2, -0.1, 0.0]), 3.0
    np.testing.assert_allclose(dcm(c, cd, w), c + cd / w)                          # eq. 3.3
    ldot = np.array([10.0, -5.0, 2.0])
    np.testing.assert_allclose(vrp(c, ldot, 77.0, w, 0.5), c - ldot / (77.0 * (w * w - 0.5)))  # eq. 3.4


@pytest.mark.parametrize("omega_dot", [0.0, 0.4])
def test_task_vrp_gives_the_commanded_dcm_rate(omega_dot):
    m = _Model([0.02, -0.01, 0.98], [0.05, 0.02, -0.01])
    task = DcmTask(weight=10.0, k_xi=4.0, k_xi_z=6.0, omega=3.2)
    task.omega_dot = omega_dot
    task.reference = ComTrajectory(np.array([0.0, 0.0, 1.0]))
    term = task.term(m, QpLayout(44, ("left_foot",)), 0.0)
    w = task.omega
    xi = dcm(m.com, m.vcom, w)
    xi_dot_des = -np.array([4.0, 4.0, 6.0]) * (xi - np.array([0.0, 0.0, 1.0]))
    # eq. 3.5 with the task's VRP reproduces the commanded DCM rate
    np.testing.assert_allclose((w - omega_dot / w) * (xi - task.r_vrp), xi_dot_des, atol=1e-12)
    # eq. 3.4: the momentum rate asked of the QP pushes the CoM away from that VRP
    np.testing.assert_allclose(vrp(m.com, task.ldot_des, m.mass, w, omega_dot), task.r_vrp, atol=1e-12)
    np.testing.assert_allclose(term.b, task.ldot_des / m.mass)     # task in m/s^2 (A / m)


def test_closed_loop_dcm_law_converges_to_the_reference():
    """Point-mass CoM driven by the task's ldot converges to a reference (stable DCM feedback)."""
    m = _Model([0.05, -0.03, 0.95], [0.0, 0.0, 0.0])
    task = DcmTask(weight=1.0, k_xi=4.0, k_xi_z=6.0, omega=3.2)
    task.reference = ComTrajectory(np.array([0.0, 0.0, 1.0]))
    task.reference.move_to([0.3, 0.0, 1.0], 0.0, 3.0, [0.0, 0.0, 1.0])
    dt = 1e-3
    for k in range(6000):
        task.term(m, QpLayout(44, ("left_foot",)), k * dt)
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
    with pytest.raises(ValueError, match="omega"):
        DcmTask(1.0, 4.0, 6.0, omega=0.0)

"""PelvisOrientationTask (tasks/pelvis_orientation.py): upright at the handover yaw, PD in the world."""
import numpy as np
import pinocchio as pin
import pytest

from escher_core.control.tasks import PelvisOrientationTask
from escher_core.rotations import matrix_to_quat, quat_to_matrix

from .helpers import context


def _with_rotation(q, R):
    q = q.copy()
    q[3:7] = matrix_to_quat(R)
    return q


def test_activate_keeps_the_yaw_and_levels_the_pelvis(model, config, box_state):
    q, v, _ = box_state
    yaw, tilt = 0.4, 0.1
    R = pin.rpy.rpyToMatrix(tilt, 0.0, yaw)
    task = PelvisOrientationTask()
    task.activate(context(model, config, _with_rotation(q, R), np.zeros_like(v)))
    np.testing.assert_allclose(task.rotation_ref, pin.rpy.rpyToMatrix(0.0, 0.0, yaw), atol=1e-12)


def test_term_is_a_pd_on_the_world_rotation_error(model, config, box_state):
    q, v, _ = box_state
    task = PelvisOrientationTask()                 # reference: upright, yaw 0
    R = pin.rpy.rpyToMatrix(0.1, 0.0, 0.0)          # rolled 0.1 rad about the world x axis
    v = np.zeros_like(v)
    v[3:6] = [0.0, 0.0, 0.2]                         # yawing at 0.2 rad/s (pelvis frame)
    ctx = context(model, config, _with_rotation(q, R), v)
    term = task.term(ctx)
    g = config.gains
    omega_world = R @ v[3:6]
    np.testing.assert_allclose(term.b, g.pelvis_kp * np.array([-0.1, 0.0, 0.0]) - g.pelvis_kd * omega_world,
                               atol=1e-12)
    np.testing.assert_allclose(term.A, quat_to_matrix(ctx.model.q[3:7]), atol=1e-15)   # world = R qdd_ang
    assert list(term.cols) == [3, 4, 5] and term.weight == config.weights.pelvis_orientation
    assert term.b[0] == pytest.approx(-g.pelvis_kp * 0.1)       # pushes back towards upright

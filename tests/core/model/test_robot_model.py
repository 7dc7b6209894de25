"""Pinocchio model of escher.urdf (escher_core.model.RobotModel) against PyBullet and itself."""
import numpy as np
import pinocchio as pin
import pytest

from escher_core.model import RobotModel
from escher_core.model.postures import NOMINAL_STANCE, posture_vector
from escher_core.sim.world import EscherWorld


@pytest.fixture(scope="module")
def model():
    return RobotModel()


@pytest.fixture(scope="module")
def world():
    w = EscherWorld("standing")
    yield w
    w.close()


def _random_state(model, seed):
    rng = np.random.default_rng(seed)
    q = model.neutral_q()
    q[:3] = rng.normal(size=3) * 0.1 + [0, 0, 1.0]
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    q[7:] = rng.uniform(model.lower_limits, model.upper_limits)
    v = rng.normal(size=model.nv) * 0.5
    return q, v


def test_joint_order_mass_and_limits_match_the_simulation(model, world):
    assert model.nq == 45 and model.nv == 44 and model.nj == 38
    assert list(model.joint_names) == list(world.joint_names)
    assert model.mass == pytest.approx(world.mass, rel=1e-9)
    np.testing.assert_allclose(model.effort_limits, world.effort_limits)
    np.testing.assert_allclose(model.lower_limits, world.position_limits[0])
    np.testing.assert_allclose(model.upper_limits, world.position_limits[1])


def test_com_contact_frames_and_corners_match_pybullet(model, world):
    for _ in range(50):
        world.step(world.joint_hold_efforts())
    st = world.state()
    model.update(st.q, st.v)
    gt = world.ground_truth()
    np.testing.assert_allclose(model.com, gt.com, atol=1e-6)
    np.testing.assert_allclose(model.vcom, gt.com_velocity, atol=1e-4)
    for name, frame in (("left_foot", "l_sole"), ("right_foot", "r_sole"),
                        ("left_hand", "l_palm"), ("right_hand", "r_palm")):
        p_bt, R_bt = world.frame_pose(frame)
        p, R = model.contact_pose[name]
        np.testing.assert_allclose(p, p_bt, atol=1e-6)
        np.testing.assert_allclose(R, R_bt, atol=1e-6)
    # sole corners: 0.22 x 0.12 m box, on the ground while standing
    c = model.contact_points_world("left_foot")
    assert np.ptp(c[:, 0]) == pytest.approx(0.22, abs=1e-3)
    assert np.ptp(c[:, 1]) == pytest.approx(0.12, abs=1e-3)
    assert np.all(np.abs(c[:, 2]) < 3e-3)


def test_dynamics_quantities_are_consistent(model):
    q, v = _random_state(model, 1)
    model.update(q, v)
    M = model.M
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.min(np.linalg.eigvalsh(M)) > 0
    assert M[0, 0] == pytest.approx(model.mass)
    # centroidal momentum: A v = h_G, linear part = m * vcom
    np.testing.assert_allclose(model.A @ v, model.hg, atol=1e-9)
    np.testing.assert_allclose(model.hg[:3], model.mass * model.vcom, atol=1e-9)
    # h at v = 0 is gravity: base rows carry the weight
    model.update(q, np.zeros(model.nv))
    R = model.base_rotation
    np.testing.assert_allclose(R @ model.h[:3], [0, 0, model.mass * 9.81], rtol=1e-6, atol=1e-6)


def test_jdot_v_and_adot_v_match_finite_differences(model):
    q, v = _random_state(model, 2)
    dt = 1e-6
    model.update(q, v)
    J0 = {c: model.contact_J[c].copy() for c in model.contacts}
    Jd = {c: model.contact_Jdot_v[c].copy() for c in model.contacts}
    A0, Ad = model.A.copy(), model.Adot_v.copy()
    q1 = pin.integrate(model.model, q, v * dt)
    model.update(q1, v)
    for c in model.contacts:
        # classical acceleration of the frame origin at qdd = 0 (LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose((model.contact_J[c] @ v - J0[c] @ v) / dt, Jd[c], atol=2e-4)
    np.testing.assert_allclose((model.A @ v - A0 @ v) / dt, Ad, atol=5e-3)


def test_structural_sparsity_covers_every_nonzero(model):
    pat = model.mass_matrix_pattern()
    for seed in range(3):
        model.update(*_random_state(model, 10 + seed))
        assert not np.any((model.M != 0) & ~pat)
        for c in model.contacts:
            mask = np.zeros(model.nv, bool)
            mask[model.jacobian_support(c)] = True
            assert not np.any(model.contact_J[c][:, ~mask] != 0)


def test_bad_state_is_rejected(model):
    q = model.neutral_q()
    q[7:] = posture_vector(NOMINAL_STANCE, model.joint_names)
    with pytest.raises(ValueError, match="q must have 45"):
        model.update(q[:-1], np.zeros(model.nv))
    with pytest.raises(ValueError, match="v must have 44"):
        model.update(q, np.zeros(3))
    bad = q.copy()
    bad[3:7] = [0, 0, 0, 2.0]
    with pytest.raises(ValueError, match="quaternion"):
        model.update(bad, np.zeros(model.nv))
    bad = q.copy()
    bad[10] = np.nan
    with pytest.raises(ValueError, match="finite"):
        model.update(bad, np.zeros(model.nv))
    with pytest.raises(FileNotFoundError):
        RobotModel("/nonexistent/escher.urdf")


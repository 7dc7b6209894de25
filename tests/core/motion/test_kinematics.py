"""The motion manager's inputs from the real ESCHER model (Pinocchio): DCM, support, palm speeds."""
from __future__ import annotations

import math

import numpy as np
import pytest

from escher_core.model import names
from escher_core.motion.estimate import StateEstimate
from escher_core.motion.kinematics import MotionKinematics


@pytest.fixture(scope="module")
def kin():
    return MotionKinematics()


def standing_q(kin, z=1.0):
    q = kin.model.neutral_q()
    q[2] = z
    return q


def test_dcm_of_a_robot_at_rest_is_its_com(kin):
    q, v = standing_q(kin), np.zeros(kin.model.nv)
    inp = kin.inputs(q, v)
    com = kin.model.com_position(q)
    assert np.allclose(inp.dcm[:2], com[:2], atol=1e-12) and np.allclose(inp.com, com, atol=1e-12)
    assert set(inp.contact_frames) == set(names.CONTACTS)
    for contact in names.FEET:      # each sole frame: its origin the mean of the sole's corners
        p, r = inp.contact_frames[contact]
        assert np.allclose(p, kin.model.contact_points_world(contact).mean(axis=0), atol=1e-12)
        assert np.allclose(r.T @ r, np.eye(3), atol=1e-9)
    assert inp.hand_speeds == {"left_hand": 0.0, "right_hand": 0.0}


def test_the_contact_frames_of_a_tick_stay_those_of_its_state(kin):
    # the motion manager keeps a tick's frames while the model moves on to the next state
    q, v = standing_q(kin), np.zeros(kin.model.nv)
    first = kin.inputs(q, v)
    est = StateEstimate(state_timeout=0.1)
    est.ingest(0.0, first)
    assert est.frames is not None and est.t == 0.0           # a complete estimate: frames taken
    kept = {c: p.copy() for c, (p, _) in first.contact_frames.items()}
    kin.inputs(standing_q(kin, z=1.3), v)                     # the model updated 0.3 m higher
    for c in names.CONTACTS:
        assert np.allclose(first.contact_frames[c][0], kept[c], atol=1e-12)


def test_dcm_shifts_by_velocity_over_omega(kin):
    q, v = standing_q(kin), np.zeros(kin.model.nv)
    v[0] = 0.2                                   # base (and whole robot) moving at 0.2 m/s along x
    inp = kin.inputs(q, v)
    com = kin.model.com_position(q)
    ground = float(np.mean([kin.model.contact_points_world(f)[:, 2] for f in names.FEET]))
    omega = math.sqrt(9.81 / (com[2] - ground))
    assert inp.dcm[0] == pytest.approx(com[0] + 0.2 / omega, abs=1e-6)
    assert inp.hand_speeds["left_hand"] == pytest.approx(0.2, abs=1e-9)


def test_palm_speed_under_base_yaw_rate(kin):
    q, v = standing_q(kin), np.zeros(kin.model.nv)
    v[5] = 0.5                                   # yaw rate 0.5 rad/s about the pelvis z axis
    inp = kin.inputs(q, v)
    r = inp.contact_frames["right_hand"][0][:2] - q[:2]     # palm offset from the pelvis axis, m
    assert inp.hand_speeds["right_hand"] == pytest.approx(0.5 * np.linalg.norm(r), rel=1e-9)


def test_elbow_rate_moves_only_that_palm(kin):
    q, v = standing_q(kin), np.zeros(kin.model.nv)
    i = kin.joint_names.index("r_elbow_pitch")
    v[6 + i] = 1.0
    inp = kin.inputs(q, v)
    assert inp.hand_speeds["right_hand"] > 0.1 and inp.hand_speeds["left_hand"] == 0.0

"""The ESCHER URDF loaded in Pinocchio (free-flyer) and PyBullet: joints, mass, inertia, geometry."""
from __future__ import annotations

import importlib.util
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pybullet as p
import pytest

from escher_core import paths
from escher_core.model.postures import HAND_ON_BOX, NOMINAL_STANCE

URDF = paths.robot_description("escher.urdf")
TOTAL_MASS = 77.0

LEG = ["hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"]
ARM = ["shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow_pitch", "elbow_roll",
       "wrist_pitch", "wrist_yaw"]
HAND = ["finger_1", "finger_2", "thumb"]
TORSO_HEAD = ["torso_yaw", "torso_pitch", "torso_roll", "neck_yaw", "neck_pitch", "lidar_roll"]
EXPECTED_JOINTS = ({f"{s}_{j}" for s in "lr" for j in LEG + ARM + HAND} | set(TORSO_HEAD))
FRAMES = ["l_ankle_ft", "r_ankle_ft", "l_sole", "r_sole", "pelvis_imu", "l_palm", "r_palm"]


@pytest.fixture(scope="module")
def model():
    return pin.buildModelFromUrdf(str(URDF), pin.JointModelFreeFlyer())


@pytest.fixture(scope="module")
def bullet():
    c = p.connect(p.DIRECT)
    body = p.loadURDF(str(URDF), flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=c)
    yield c, body
    p.disconnect(c)


def _standing_q(model, posture):
    """Pinocchio q in `posture`, the pelvis placed so the lower sole is on z = 0."""
    data = model.createData()
    q = pin.neutral(model)
    for name, a in posture.items():
        q[model.joints[model.getJointId(name)].idx_q] = a
    pin.framesForwardKinematics(model, data, q)
    q[2] -= min(data.oMf[model.getFrameId(f)].translation[2] for f in ("l_sole", "r_sole"))
    pin.framesForwardKinematics(model, data, q)
    return q, data


def test_generator_reproduces_the_committed_urdf():
    spec = importlib.util.spec_from_file_location(
        "make_escher_urdf", paths.robot_description("make_escher_urdf.py"))
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    assert gen.build().text() == URDF.read_text(), "rerun robot_description/make_escher_urdf.py"


def test_pinocchio_and_pybullet_have_the_38_named_joints_in_the_same_order(model, bullet):
    c, body = bullet
    assert (model.nq, model.nv) == (7 + 38, 6 + 38)
    pin_names = list(model.names[2:])
    assert set(pin_names) == EXPECTED_JOINTS
    n = p.getNumJoints(body, physicsClientId=c)
    infos = [p.getJointInfo(body, j, physicsClientId=c) for j in range(n)]
    revolute = [i[1].decode() for i in infos if i[2] == p.JOINT_REVOLUTE]
    fixed = {i[1].decode() for i in infos if i[2] == p.JOINT_FIXED}
    assert revolute == pin_names
    assert set(FRAMES) <= fixed
    for f in FRAMES:
        assert model.existFrame(f), f
    assert p.getBodyInfo(body, physicsClientId=c)[0].decode() == "pelvis"


def test_the_file_names_the_torso_neck_head_joints():
    text = URDF.read_text()
    assert "torso / neck / head: the 6 DoF beyond legs, arms and hands are " + ", ".join(TORSO_HEAD) in text


def test_total_mass_agrees_and_is_77_kg(model, bullet):
    c, body = bullet
    m_pin = pin.computeTotalMass(model)
    m_pb = sum(p.getDynamicsInfo(body, j, physicsClientId=c)[0]
               for j in range(-1, p.getNumJoints(body, physicsClientId=c)))
    assert abs(m_pin - m_pb) / m_pin < 1e-3
    assert abs(m_pin - TOTAL_MASS) < 0.01


def test_inertias_are_physically_valid(model, bullet):
    c, body = bullet
    for inertia, name in zip(model.inertias[1:], model.names[1:]):
        eig = np.linalg.eigvalsh(inertia.inertia)
        assert inertia.mass > 0 and eig.min() > 0, name
        a, b, cc = eig
        assert a + b >= cc * (1 - 1e-9), f"{name}: triangle inequality {eig}"
    for j in range(-1, p.getNumJoints(body, physicsClientId=c)):
        d = np.array(p.getDynamicsInfo(body, j, physicsClientId=c)[2])
        assert d.min() > 0 and 2 * d.max() <= d.sum() * (1 + 1e-9), (j, d)


def test_standing_com_and_height_are_plausible(model):
    q, data = _standing_q(model, NOMINAL_STANCE)
    com = pin.centerOfMass(model, model.createData(), q)
    assert 0.85 <= com[2] <= 1.15
    # CoM over the support polygon of the two soles (x within the sole length, y between the feet)
    soles = [data.oMf[model.getFrameId(f)].translation for f in ("l_sole", "r_sole")]
    assert abs(com[0] - soles[0][0]) < 0.11 and soles[1][1] < com[1] < soles[0][1]
    # Height: the top of the visual boxes, legs straight (neutral), soles on the ground.
    q0, data0 = _standing_q(model, {})
    top = 0.0
    for link in ET.parse(URDF).getroot().iter("link"):
        for vis in link.iter("visual"):
            size = np.array([float(x) for x in vis.find("geometry/box").get("size").split()])
            xyz = np.array([float(x) for x in vis.find("origin").get("xyz").split()])
            M = data0.oMf[model.getFrameId(link.get("name"))]
            top = max(top, (M.translation + M.rotation @ (xyz + size / 2))[2])
    assert 1.75 <= top <= 1.85, top


def test_limits_are_plausible_and_the_postures_respect_them(model):
    lo, hi = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
    eff, vel = model.effortLimit[6:], model.velocityLimit[6:]
    names = list(model.names[2:])
    by = dict(zip(names, zip(lo, hi, eff, vel)))
    for s in "lr":
        assert by[f"{s}_hip_pitch"][2] == pytest.approx(290) and by[f"{s}_knee"][2] == pytest.approx(290)
        for j in ("hip_yaw", "hip_roll", "ankle_pitch", "ankle_roll"):
            assert by[f"{s}_{j}"][2] < 290
        for j in ARM:
            assert 20 <= by[f"{s}_{j}"][2] <= 60
        for j in HAND:
            assert by[f"{s}_{j}"][2] <= 10
        assert by[f"{s}_knee"][1] > 1.5  # a deeply bent knee is possible
    assert np.all(vel > 0) and np.all(vel < 10) and np.all(lo < hi)
    for posture in (NOMINAL_STANCE, HAND_ON_BOX):
        assert set(posture) == set(names)
        for n, a in posture.items():
            assert by[n][0] <= a <= by[n][1], n


def test_hand_on_box_puts_the_right_palm_flat_on_the_box_top(model):
    q, data = _standing_q(model, HAND_ON_BOX)
    M = data.oMf[model.getFrameId("r_palm")]
    np.testing.assert_allclose(M.translation, [0.42, -0.30, 1.20], atol=2e-3)
    assert M.rotation[:, 2] @ [0, 0, 1] > np.cos(np.radians(1.0))  # palm normal up

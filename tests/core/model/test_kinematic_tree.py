"""The URDF joint tree as tf composes it gives Pinocchio's frame placements (any posture, any base)."""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from escher_core import paths
from escher_core.model import names
from escher_core.model.kinematic_tree import KinematicTree, rpy_to_quat
from escher_core.rotations import quat_to_matrix

URDF = paths.robot_description("escher.urdf")


@pytest.fixture(scope="module")
def tree():
    return KinematicTree.from_file(URDF)


def test_rpy_matches_pinocchio():
    rpy = np.array([0.3, -1.1, 2.4])
    np.testing.assert_allclose(quat_to_matrix(rpy_to_quat(rpy)), pin.rpy.rpyToMatrix(rpy), atol=1e-12)


def test_the_tree_has_every_link_once_and_the_pelvis_as_root(tree):
    assert tree.root == names.BASE_FRAME
    assert len(tree.moving) == 38 and len(set(tree.links)) == len(tree.links)
    children = [j.child for j in tree.fixed + tree.moving]
    assert sorted(children + [tree.root]) == sorted(tree.links)
    frames = [*names.CONTACT_FRAMES.values(), *names.ANKLE_FT_FRAMES.values(), names.IMU_FRAME]
    assert set(frames) <= set(tree.links)


def test_composed_link_poses_equal_pinocchio_frames(tree):
    model = pin.buildModelFromUrdf(str(URDF), pin.JointModelFreeFlyer())
    data = model.createData()
    rng = np.random.default_rng(3)
    for _ in range(3):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        pin.framesForwardKinematics(model, data, q)
        positions = [q[model.joints[model.getJointId(n)].idx_q] for n in tree.moving_names]
        poses = tree.link_poses(positions, q[:3], q[3:7] / np.linalg.norm(q[3:7]))
        for link in rng.choice(tree.links, 12, replace=False).tolist() + ["r_palm", "l_ankle_ft"]:
            M = data.oMf[model.getFrameId(link, pin.BODY)]
            xyz, quat = poses[link]
            np.testing.assert_allclose(xyz, M.translation, atol=1e-9, err_msg=link)
            np.testing.assert_allclose(quat_to_matrix(quat), M.rotation, atol=1e-9, err_msg=link)

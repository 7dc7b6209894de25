"""The robot body in PyBullet (sim/body.py): state in Pinocchio's convention for the pelvis link frame."""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import pybullet as p

from escher_core import paths
from escher_core.sim.world import EscherWorld

from .helpers import hold


def test_state_is_in_pinocchio_convention_for_the_pelvis_link_frame():
    w = EscherWorld("standing")
    try:
        w.apply_wrench("pelvis", [30.0, 20.0, 0.0], [0.0, 0.0, 8.0], duration=0.05)
        hold(w, 0.05)
        s = w.state()
        model = pin.buildModelFromUrdf(str(paths.robot_description("escher.urdf")),
                                       pin.JointModelFreeFlyer())
        data = model.createData()
        pin.forwardKinematics(model, data, s.q, s.v)
        pin.updateFramePlacements(model, data)
        for frame in ("l_sole", "r_palm", "pelvis_imu"):
            pos, R = w.frame_pose(frame)
            M = data.oMf[model.getFrameId(frame)]
            np.testing.assert_allclose(M.translation, pos, atol=1e-6)
            np.testing.assert_allclose(M.rotation, R, atol=1e-6)
        # base twist: the pelvis link origin velocity in the local frame
        vel = pin.getFrameVelocity(model, data, model.getFrameId("r_palm"), pin.LOCAL_WORLD_ALIGNED)
        ls = p.getLinkState(w.robot, w.link_index("r_palm"), computeLinkVelocity=1,
                            physicsClientId=w.client)
        np.testing.assert_allclose(vel.linear, ls[6], atol=1e-5)
        np.testing.assert_allclose(vel.angular, ls[7], atol=1e-5)
    finally:
        w.close()

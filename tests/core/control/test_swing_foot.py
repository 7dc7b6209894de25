"""Swing-foot task of the whole-body QP (escher_core.control.tasks.swing_foot)."""
import numpy as np
import pytest

from escher_core.control import MomentumController
from escher_core.control.sim_loop import ClosedLoop
from escher_core.locomotion.swing import SwingSample
from escher_core.rotations import rot_z, yaw_of
from escher_core.sim.world import EscherWorld


@pytest.fixture(scope="module")
def standing():
    world = EscherWorld("standing", physics_rate=1000.0)
    ctrl = MomentumController()
    loop = ClosedLoop(world, ctrl)
    loop.hold(0.3)
    loop.handover()
    loop.run(0.2)
    return world, ctrl


def test_a_foot_out_of_the_contact_set_accelerates_as_its_task_asks(standing):
    world, ctrl = standing
    st = world.state()
    ctrl.model.update(st.q, st.v)
    p, R = ctrl.model.contact_pose["right_foot"]
    ref = SwingSample(p + [0.0, 0.0, 0.02], np.zeros(3), np.zeros(3), rot_z(yaw_of(R) + 0.05), np.zeros(3),
                      np.zeros(3))
    ctrl.set_contact_weights({"right_foot": 0.0})
    ctrl.set_swing_target("right_foot", ref)
    try:
        res = ctrl.step(st.q, st.v, st.time)
    finally:
        ctrl.set_contact_weights({"right_foot": 1.0})
        ctrl.set_swing_target("right_foot", None)
    assert not res.fallback and res.contacts == ["left_foot"]
    m, g = ctrl.model, ctrl.config.gains
    acc = m.contact_J["right_foot"] @ res.qdd + m.contact_Jdot_v["right_foot"]
    v = m.contact_vel["right_foot"]
    want_lin = g.swing_kp * (ref.position - p) - g.swing_kd * v[:3]
    np.testing.assert_allclose(acc[:3], want_lin, atol=0.05 * np.abs(want_lin).max())
    assert acc[5] == pytest.approx(g.swing_rotation_kp * 0.05 - g.swing_rotation_kd * v[5], rel=0.05)
    # the stance foot keeps still and carries the whole weight
    still = m.contact_J["left_foot"] @ res.qdd + m.contact_Jdot_v["left_foot"]
    assert np.abs(still).max() < 0.05
    assert res.world_forces["left_foot"][2] == pytest.approx(ctrl.model.mass * 9.81, rel=0.1)


def test_swing_target_names_a_foot():
    ctrl = MomentumController()
    with pytest.raises(ValueError, match="foot"):
        ctrl.set_swing_target("right_hand", None)

"""The end-effector force controller of the three-link arm (three_link/controller.py) on the
stick-slip wall: it holds a force 0.01% under the Coulomb limit and slips 0.1% over it."""
import pytest

from escher_core.three_link.arm_model import ThreeLinkModel
from escher_core.three_link.controller import EndEffectorForceController
from escher_core.three_link.world import WALL_NORMAL, WALL_TANGENT, ThreeLinkWorld


def _hold(mu_s, mu_k, f_n, f_t, seconds=1.0):
    """Press the wall with (f_n, f_t) through the force controller; return whether it slipped."""
    model = ThreeLinkModel()
    with ThreeLinkWorld(mu_s, mu_k) as world:
        ctrl = EndEffectorForceController(model, world.q_initial, -WALL_NORMAL, WALL_TANGENT)
        n = int(round(seconds / world.dt))
        for i in range(2 * n):
            q, v = world.joint_state()
            world.step(ctrl.torques(q, v, f_n, f_t if i >= n else 0.0))
        truth = world.ground_truth()
        return world.contact.slip_events > 0, truth


@pytest.mark.parametrize("fraction, slips", [(0.999, False), (0.9999, False), (1.001, True)])
def test_arm_stick_limit_within_0_1_percent(fraction, slips):
    # mu_s F_N = 0.3 * 10 N = 3 N: 0.1% and 0.01% below it hold for 1 s, 0.1% above it slips
    # (3 mN over the limit: the tangential damping of 100 N*s/m lets it creep at 3e-5 m/s, above
    # the 1e-5 m/s at which a contact on the Coulomb limit counts as sliding)
    slipped, truth = _hold(0.3, 0.2, 10.0, fraction * 3.0)
    assert slipped == slips
    if not slips:
        assert truth["f_t"] == pytest.approx(fraction * 3.0, rel=1e-6)
        assert truth["f_n"] == pytest.approx(10.0, rel=1e-6)
    else:
        assert truth["sliding"] and truth["f_t"] == pytest.approx(0.2 * truth["f_n"], rel=1e-3)

"""The joint hold a controller that went away leaves (issue 18, the comms manager's drop_controller):
of the posture the robot is in, with the last command as feedforward. Against stand-prep from the
same moment: no torque jump at the switch and the posture kept, where stand-prep pulls the robot
back to its own posture."""
from __future__ import annotations

import numpy as np
import pytest

from escher_core.control import MomentumController
from escher_core.control.sim_loop import ClosedLoop
from escher_core.sim.world import EscherWorld


def _after_control(hold):
    """1 s under the controller in the hand-on-box posture (the palm above the box), then 1 s of
    `hold`; (largest one-tick change of a joint's effort at the switch N m, largest joint motion
    over the hold rad, pelvis height drop m)."""
    world = EscherWorld("box")
    world.reset("hand_on_box")
    ctrl = MomentumController()
    ctrl.set_posture_reference("hand_on_box")
    loop = ClosedLoop(world, ctrl, hold_target="hand_on_box")
    loop.hold(0.5)
    loop.handover()
    res = loop.run(1.0)
    last, q0, z0 = res.tau.copy(), world.joint_positions(), world.state().q[2]
    taus = [last]
    for _ in range(1000):
        tau = world.joint_hold_efforts(q0, last) if hold == "drop" else world.joint_hold_efforts()
        world.step(tau)
        taus.append(tau)
    jump = float(np.max(np.abs(taus[1] - taus[0])))
    moved = float(np.max(np.abs(world.joint_positions() - q0)))
    drop = float(z0 - world.state().q[2])
    world.close()
    return jump, moved, drop


@pytest.fixture(scope="module")
def holds():
    return {hold: _after_control(hold) for hold in ("drop", "stand_prep")}


def test_the_drop_hold_switches_without_a_torque_jump_and_keeps_the_posture(holds):
    jump, moved, drop = holds["drop"]
    assert jump <= 5.0, f"{jump:.1f} N m at the switch"
    assert moved <= 0.02, f"a joint moved {moved:.4f} rad in 1 s of the hold"
    assert abs(drop) <= 0.005


def test_stand_prep_from_the_same_moment_jumps_and_moves(holds):
    """What the comms manager did before: pulled to stand-prep, the arm leaves the box posture."""
    jump, moved, _ = holds["stand_prep"]
    assert jump > 4 * max(holds["drop"][0], 1.0)
    assert moved > 5 * holds["drop"][1]

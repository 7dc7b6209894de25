"""Closed-loop acceptance of the momentum controller in EscherWorld (PyBullet, 1 kHz physics and
1 kHz control, pure Python, no ROS).  Thesis Ch. 3.3, 4.2-4.4."""
from __future__ import annotations

import numpy as np

from escher_core.control import MomentumController
from escher_core.control.sim_loop import ClosedLoop
from escher_core.sim.posture import HAND_ON_BOX
from escher_core.sim.world import EscherWorld


def _standing_loop():
    world = EscherWorld("standing", physics_rate=1000.0)
    loop = ClosedLoop(world, MomentumController())
    loop.hold(0.3)
    loop.handover()
    return loop


def _box_loop():
    """Right palm on the box top (scenario_box, HAND_ON_BOX), controller in charge, hand loaded."""
    world = EscherWorld("box", physics_rate=1000.0)
    world.reset("hand_on_box")
    ctrl = MomentumController()
    ctrl.set_posture_reference("hand_on_box")
    loop = ClosedLoop(world, ctrl, hold_target=HAND_ON_BOX)
    loop.hold(0.3)
    assert world.ground_truth().palms["right"].in_contact, "palm is not on the box after the hold"
    loop.handover()
    loop.run(0.2)
    # smooth loading of the hand contact over 1 s (motion manager's contact weight ramp)
    loop.run(1.0, before_tick=lambda k: ctrl.set_contact_weights({"right_hand": (k + 1) / 1000.0}))
    return loop


def _pelvis_height(loop):
    return loop.world.state().q[2]


def test_stands_30_s_after_handover_from_joint_hold():
    loop = _standing_loop()
    c0 = loop.com()
    z0 = _pelvis_height(loop)
    drift = []
    loop.run(30.0, on_tick=lambda k, r: drift.append(np.linalg.norm((loop.com() - c0)[:2]))
             if k % 100 == 0 else None)
    drift.append(np.linalg.norm((loop.com() - c0)[:2]))
    assert max(drift) < 0.01, f"CoM horizontal drift {max(drift):.4f} m (limit 0.01)"
    assert abs(_pelvis_height(loop) - z0) < 0.02, "pelvis height changed: fell or sagged"
    assert loop.fallbacks == 0
    assert loop.max_violation <= loop.ctrl.config.qp.max_violation


def test_rejects_40_N_lateral_push_on_pelvis():
    loop = _standing_loop()
    c0 = loop.com()
    loop.run(0.3)
    loop.world.apply_wrench("pelvis", [0.0, 40.0, 0.0], duration=0.1)
    dev = []
    loop.run(3.0, on_tick=lambda k, r: dev.append(np.linalg.norm((loop.com() - c0)[:2])))
    peak = max(dev)
    assert peak > 0.002, f"the push barely moved the CoM ({peak:.4f} m): is it applied?"
    assert dev[-1] < 0.01, f"CoM still {dev[-1]:.4f} m away 3 s after the push (limit 0.01)"
    assert min(r for r in dev[-500:]) >= 0 and max(dev[-500:]) < 0.01
    assert _pelvis_height(loop) > 0.9
    assert loop.fallbacks == 0
    assert loop.max_violation <= loop.ctrl.config.qp.max_violation


def test_hand_wrench_tracking_and_friction_limit_on_box():
    loop = _box_loop()
    ctrl, world = loop.ctrl, loop.world
    truth = lambda: world.ground_truth().palms["right"]  # noqa: E731

    # normal force 15 N (default mu_hand 0.2)
    ctrl.set_hand_wrench("right", [0.0, 0.0, 15.0])
    fn = []
    loop.run(1.5, on_tick=lambda k, r: fn.append(truth().force[2]) if k >= 1000 else None)
    assert np.all(np.abs(np.array(fn) - 15.0) < 1.0), f"F_N {min(fn):.2f}..{max(fn):.2f} N, want 15 +- 1"

    # tangential 5 N along palm x at mu_hand 0.5 (parameter change applied at the next tick)
    ctrl.set_friction("right_hand", 0.5)
    ctrl.set_hand_wrench("right", [5.0, 0.0, 15.0])
    ft = []
    loop.run(1.5, on_tick=lambda k, r: ft.append(truth().force[:3]) if k >= 1000 else None)
    ft = np.array(ft)
    assert np.all(np.abs(ft[:, 0] - 5.0) < 0.5), f"F_T {ft[:, 0].min():.2f}..{ft[:, 0].max():.2f} N"
    assert np.all(np.abs(ft[:, 2] - 15.0) < 1.0)
    assert not truth().sliding

    # mu_hand 0.2 with the same 5 N request: the commanded tangential force stays inside 0.2 F_N
    ctrl.set_friction("right_hand", 0.2)
    ratios = []

    def check(k, r):
        w = r.wrenches["right_hand"]
        ratios.append(np.hypot(w[0], w[1]) / w[2])
    loop.run(1.0, on_tick=check)
    assert max(ratios) <= 0.2 + 1e-6, f"commanded F_T/F_N reached {max(ratios):.4f} > 0.2"
    assert loop.fallbacks == 0
    assert loop.max_violation <= ctrl.config.qp.max_violation


def test_com_moves_forward_with_the_hand_carrying_load():
    """Thesis 4.4: with the hand on the box the CoM is moved forward.  0.15 m puts the CoM beyond
    the toes (x = 0.14 m), so the hand must carry part of the weight.  (The thesis' 0.3 m is not
    statically possible here: it would need ~450 N on the palm, above the 150 N hand limit and
    the 40 N m elbow.)"""
    loop = _box_loop()
    ctrl, world = loop.ctrl, loop.world
    toe_x = max(world.frame_pose(f"{s}_sole")[0][0] for s in "lr") + 0.11
    c0 = loop.com()
    target = ctrl.com_reference + np.array([0.15, 0.0, 0.0])
    ctrl.set_com_target(target, world.time, duration=3.0)
    loop.run(4.5)
    c = loop.com()
    fn = world.ground_truth().palms["right"].force[2]
    assert abs(c[0] - (c0[0] + 0.15)) < 0.015, f"CoM moved {c[0] - c0[0]:.3f} m, want 0.15 +- 0.015"
    assert c[0] > toe_x, "CoM is not beyond the toes"
    assert fn > 50.0, f"hand carries only {fn:.1f} N"
    assert _pelvis_height(loop) > 0.9
    assert loop.fallbacks == 0
    assert loop.max_violation <= ctrl.config.qp.max_violation

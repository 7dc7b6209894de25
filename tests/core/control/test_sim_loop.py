"""Closed-loop acceptance of the momentum controller in EscherWorld (control/sim_loop.py: PyBullet,
1 kHz physics and 1 kHz control, pure Python, no ROS).  Thesis Ch. 3.3, 4.2-4.4."""
from __future__ import annotations

import numpy as np
import pybullet as p

from escher_core.control import MomentumController
from escher_core.control.sim_loop import ClosedLoop
from escher_core.sim.world import EscherWorld
from tests.table_scene import COM_RISE, COM_SHIFT_X, MU_HAND, TABLE_HAND_MAX_FORCE

SOLE_HALF_LENGTH = 0.11     # m, sole collision box half length (robot_description/escher.urdf)


def _standing_loop():
    world = EscherWorld("standing", physics_rate=1000.0)
    loop = ClosedLoop(world, MomentumController())
    loop.hold(0.3)
    loop.handover()
    return loop


def _hand_loop(scenario, posture, hand_max_force=None):
    """Right palm on the support of `scenario` in `posture` (a name in POSTURES), controller in
    charge, hand contact loaded."""
    world = EscherWorld(scenario, physics_rate=1000.0)
    world.reset(posture)
    ctrl = MomentumController()
    ctrl.set_posture_reference(posture)
    if hand_max_force is not None:
        ctrl.set_parameter("limits.hand_max_force", hand_max_force)
    loop = ClosedLoop(world, ctrl, hold_target=posture)
    loop.hold(0.3)
    assert world.ground_truth().palms["right"].in_contact, f"palm is not on the {scenario} support after the hold"
    loop.handover()
    loop.run(0.2)
    loop.ramp_contact("right_hand", 1.0)     # smooth loading over 1 s (the motion manager's ramp)
    return loop


def _box_loop():
    """Right palm on the box top (scenario_box, HAND_ON_BOX), controller in charge, hand loaded."""
    return _hand_loop("box", "hand_on_box")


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
    ctrl.set_hand_wrench("right_hand", [0.0, 0.0, 15.0])
    fn = []
    loop.run(1.5, on_tick=lambda k, r: fn.append(truth().force[2]) if k >= 1000 else None)
    assert np.all(np.abs(np.array(fn) - 15.0) < 1.0), f"F_N {min(fn):.2f}..{max(fn):.2f} N, want 15 +- 1"

    # tangential 5 N along palm x at mu_hand 0.5 (parameter change applied at the next tick)
    ctrl.set_friction("right_hand", 0.5)
    ctrl.set_hand_wrench("right_hand", [5.0, 0.0, 15.0])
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
    """Thesis 4.4 in the box scene, default limits (hand_max_force 150 N): the CoM moves 0.15 m
    forward, beyond the toes (x = 0.14 m), so the hand must carry part of the weight.  The thesis'
    0.3 m is not possible in this scene: with the CoM height held the shoulder runs into the palm
    (1.2 m box top) and beyond ~0.2 m the elbow would have to fold past its -2.4 rad limit, and the
    moment about the toes would need ~495 N on the palm (tools/com_shift_feasibility.py); the table
    scene test below does the full 0.3 m."""
    loop = _box_loop()
    ctrl, world = loop.ctrl, loop.world
    toe_x = max(world.frame_pose(f"{s}_sole")[0][0] for s in "lr") + SOLE_HALF_LENGTH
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




def test_com_moves_0_3_m_forward_leaning_on_the_table():
    """Thesis 4.4, the full shift: with the right palm on a 0.72 m table the CoM moves 0.30 m
    forward (to 0.20 m beyond the toes) with the hand carrying the load, without a fall."""
    loop = _hand_loop("table", "hand_on_table", hand_max_force=TABLE_HAND_MAX_FORCE)
    ctrl, world = loop.ctrl, loop.world
    truth = lambda: world.ground_truth().palms["right"]  # noqa: E731
    toe_x = max(world.frame_pose(f"{s}_sole")[0][0] for s in "lr") + SOLE_HALF_LENGTH
    palm = world.frame_pose("r_palm")[0]
    hand_link = world.link_index("r_hand")
    touching = set()

    def watch(k, r):
        if k % 50 == 0:    # every 50 ms: which robot links touch the table
            touching.update(pt[3] for pt in p.getContactPoints(world.robot, world.box,
                                                               physicsClientId=world.client))
    c0 = loop.com()
    z0 = _pelvis_height(loop)
    # 3 s minimum-jerk shift (dcm.com_ramp_time), then 1.5 s to settle: the end state is static
    ctrl.set_com_target(ctrl.com_reference + np.array([COM_SHIFT_X, 0.0, COM_RISE]), world.time, duration=3.0)
    loop.run(4.5, on_tick=watch)
    c = loop.com()
    palm_truth = truth()
    fn = palm_truth.force[2]
    # Static moment about the toe line (the foot CoP cannot be ahead of it): the palm's vertical
    # force at lever (x_palm - x_toe) plus its backward friction force at height z_palm (at most
    # mu/sqrt(2) F_z, the inner pyramid) must balance the weight at lever (x_CoM - x_toe).
    weight = world.mass * 9.81
    need = weight * (c[0] - toe_x) / (palm[0] - toe_x + MU_HAND / np.sqrt(2.0) * palm[2])
    assert abs(c[0] - (c0[0] + COM_SHIFT_X)) < 0.015, f"CoM moved {c[0] - c0[0]:.3f} m, want 0.30 +- 0.015"
    assert abs(c[2] - (c0[2] + COM_RISE)) < 0.015, f"CoM rose {c[2] - c0[2]:.3f} m, want {COM_RISE} +- 0.015 (same tolerance)"
    assert palm_truth.in_contact and not palm_truth.sliding, "palm left the table or slides"
    assert fn >= need, f"hand carries only {fn:.1f} N; the moment about the toes needs >= {need:.1f} N"
    assert touching == {hand_link}, "a robot link other than the right hand touches the table"
    # no fall: the pelvis rose with the CoM (0.1 m of the ~0.13 m, the legs straighten under it)
    assert _pelvis_height(loop) > z0 + 0.1, "pelvis did not rise with the CoM: fell or sagged"
    assert loop.fallbacks == 0
    assert loop.max_violation <= ctrl.config.qp.max_violation

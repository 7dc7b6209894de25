#!/usr/bin/env python3
"""The momentum controller's closed-loop figures (the scenes of tests/core/control/test_sim_loop.py,
no ROS): measured values, not pass/fail, so that a change of formulation or solver can be compared.

    .venv/bin/python tools/controller_figures.py [--json] [--only stand,push,hand,box_shift,table_shift]

- stand: 30 s on both feet after the handover: largest horizontal CoM drift (m), pelvis height change.
- push: 40 N lateral on the pelvis for 0.1 s: peak CoM deviation, deviation 3 s after (m).
- hand: palm on the box, 15 N normal setpoint: F_N range over the last 0.5 s (true palm force, N);
  5 N tangential at mu 0.5: F_T and F_N ranges; at mu 0.2: the largest commanded F_T / F_N.
- box_shift: CoM 0.15 m forward with the hand on the box: CoM moved (m), palm F_N (N).
- table_shift: CoM 0.30 m forward and 0.14 m up leaning on the table: moved, rose (m), palm F_N (N).
Each scene also gives the fallbacks and the largest QP constraint violation. Figures of the thesis's
controller issue: the test's limits are in test_sim_loop.py.
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np

from escher_comms.hardware import EscherWorld
from escher_core.control import MomentumController
from escher_core.control.sim_loop import ClosedLoop

HAND = "right_hand"


def standing_loop() -> ClosedLoop:
    loop = ClosedLoop(EscherWorld("standing", physics_rate=1000.0), MomentumController())
    loop.hold(0.3)
    loop.handover()
    return loop


def hand_loop(scenario: str, posture: str, hand_max_force: float | None = None) -> ClosedLoop:
    """The right palm on the scene's support, the controller in charge, the hand loaded over 1 s."""
    world, ctrl = EscherWorld(scenario, physics_rate=1000.0), MomentumController()
    world.reset(posture)
    ctrl.set_posture_reference(posture)
    if hand_max_force is not None:
        ctrl.set_parameter("limits.hand_max_force", hand_max_force)
    loop = ClosedLoop(world, ctrl, hold_target=posture)
    loop.hold(0.3)
    loop.handover()
    loop.run(0.2)
    loop.ramp_contact(HAND, 1.0)
    return loop


def common(loop: ClosedLoop) -> dict:
    return {"fallbacks": loop.fallbacks, "max_violation": loop.max_violation}


def stand() -> dict:
    loop = standing_loop()
    c0, z0 = loop.com(), loop.world.state().q[2]
    drift = []
    loop.run(30.0, on_tick=lambda k, r: drift.append(np.linalg.norm((loop.com() - c0)[:2])) if k % 100 == 0 else None)
    return {"max_com_drift_m": max(drift), "pelvis_height_change_m": loop.world.state().q[2] - z0, **common(loop)}


def push() -> dict:
    loop = standing_loop()
    c0 = loop.com()
    loop.run(0.3)
    loop.world.apply_wrench("pelvis", [0.0, 40.0, 0.0], duration=0.1)
    dev = []
    loop.run(3.0, on_tick=lambda k, r: dev.append(np.linalg.norm((loop.com() - c0)[:2])))
    return {"peak_com_deviation_m": max(dev), "com_deviation_after_3s_m": dev[-1],
            "pelvis_height_m": loop.world.state().q[2], **common(loop)}


def hand() -> dict:
    loop = hand_loop("box", "hand_on_box")
    ctrl, world = loop.ctrl, loop.world
    palm = lambda: world.ground_truth().palms["right"]  # noqa: E731
    ctrl.set_hand_wrench(HAND, [0.0, 0.0, 15.0])
    fn = []
    loop.run(1.5, on_tick=lambda k, r: fn.append(palm().force[2]) if k >= 1000 else None)
    ctrl.set_friction(HAND, 0.5)
    ctrl.set_hand_wrench(HAND, [5.0, 0.0, 15.0])
    ft = []
    loop.run(1.5, on_tick=lambda k, r: ft.append(palm().force[:3].copy()) if k >= 1000 else None)
    ft = np.array(ft)
    ctrl.set_friction(HAND, 0.2)
    ratios = []
    loop.run(1.0, on_tick=lambda k, r: ratios.append(np.hypot(*r.wrenches[HAND][:2]) / r.wrenches[HAND][2]))
    return {"normal_15N_range_n": [min(fn), max(fn)], "tangential_5N_range_n": [float(ft[:, 0].min()), float(ft[:, 0].max())],
            "normal_during_tangential_range_n": [float(ft[:, 2].min()), float(ft[:, 2].max())],
            "max_commanded_ft_over_fn_at_mu_0_2": max(ratios), "sliding": bool(palm().sliding), **common(loop)}


def box_shift() -> dict:
    loop = hand_loop("box", "hand_on_box")
    ctrl, world = loop.ctrl, loop.world
    c0 = loop.com()
    ctrl.set_com_target(ctrl.com_reference + np.array([0.15, 0.0, 0.0]), world.time, duration=3.0)
    loop.run(4.5)
    return {"com_moved_m": loop.com()[0] - c0[0], "palm_normal_force_n": world.ground_truth().palms["right"].force[2],
            "pelvis_height_m": world.state().q[2], **common(loop)}


def table_shift() -> dict:
    loop = hand_loop("table", "hand_on_table", hand_max_force=320.0)   # tests/table_scene.py
    ctrl, world = loop.ctrl, loop.world
    c0, z0 = loop.com(), world.state().q[2]
    ctrl.set_com_target(ctrl.com_reference + np.array([0.30, 0.0, 0.14]), world.time, duration=3.0)
    loop.run(4.5)
    c, palm = loop.com(), world.ground_truth().palms["right"]
    return {"com_moved_m": c[0] - c0[0], "com_rose_m": c[2] - c0[2], "palm_normal_force_n": palm.force[2],
            "palm_sliding": bool(palm.sliding), "pelvis_rose_m": world.state().q[2] - z0, **common(loop)}


SCENES = {"stand": stand, "push": push, "hand": hand, "box_shift": box_shift, "table_shift": table_shift}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--only", default=",".join(SCENES), help=f"comma-separated scenes (default all: {','.join(SCENES)})")
    args = ap.parse_args()
    names = [n for n in args.only.split(",") if n]
    unknown = [n for n in names if n not in SCENES]
    if unknown:
        ap.error(f"unknown scene(s) {unknown}; accepted: {', '.join(SCENES)}")
    out = {}
    for n in names:
        t0 = time.perf_counter()
        out[n] = {k: (float(v) if isinstance(v, (float, np.floating)) else v) for k, v in SCENES[n]().items()}
        out[n]["wall_s"] = time.perf_counter() - t0
        if not args.json:
            print(n, json.dumps(out[n]), flush=True)
    if args.json:
        print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

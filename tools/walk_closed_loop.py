#!/usr/bin/env python3
"""Walking in the pure-Python closed loop (PyBullet 1 kHz + MomentumController, no ROS): the
acceptance walks of issue 13, measured and printed.

    .venv/bin/python tools/walk_closed_loop.py [--only forward,turn,...] [--json]
        [--step-length M] [--single-support S] [--double-support S] [--push-newtons N]

Scenarios (each from a fresh standing start, scenario "standing"): forward 2.0 m; turn 90 deg in
place; sidestep 0.5 m left; an explicit 6-step list; a lateral push on the pelvis (0.1 s, in
single support) while walking 1.0 m, outwards over the stance foot and towards the swing foot.
For each: no fall, final pelvis position error (m) and yaw error (deg) against the goal, duration
(robot time of the walk) and mean speed; ground truth (the simulator's state) is read for this
report only. Timings are wall clock and noisy on a shared machine.
"""
from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from escher_comms.hardware import EscherWorld
from escher_core.locomotion import GaitParams, StepLimits
from escher_core.locomotion.acceptance import GOALS, PUSH_AT, PUSH_DURATION, PUSH_NEWTONS, PUSH_STEP, SIX_STEPS
from escher_core.locomotion.closed_loop import WalkingLoop, standing_walking_loop

def push_hook(wl: WalkingLoop, step: int, force: float, outward: bool, at: float = PUSH_AT):
    """Push the pelvis sideways for 0.1 s at `at` of step `step`'s swing; returns (hook, record)."""
    record = {}

    def hook(k, cmd):
        if record or not cmd.phase.startswith("single") or cmd.steps_done != step:
            return
        tm = wl.plan.timings[step]
        if cmd.t_plan < tm.lift + at * (tm.touch - tm.lift):
            return
        stance = cmd.phase.rsplit("_", 1)[1]
        lateral = (1.0 if stance == "left" else -1.0) * (1.0 if outward else -1.0)
        frame = wl.plan.stances[step].frame
        direction = np.array([-math.sin(frame.yaw), math.cos(frame.yaw), 0.0]) * lateral
        wl.world.apply_wrench("pelvis", force * direction, duration=PUSH_DURATION)
        record.update(t=wl.world.time, stance=stance, force=list(force * direction))
    return hook, record


def run(name: str, limits: StepLimits, gait: GaitParams, push_newtons: float, plot_dir: str | None) -> dict:
    wl = standing_walking_loop(EscherWorld("standing", physics_rate=1000.0), limits, gait)
    hook, record = None, None
    if name in ("forward", "turn", "sidestep"):
        steps = wl.plan_to(GOALS[name])
    elif name == "six_steps":
        steps = wl.footsteps(SIX_STEPS)
    elif name in ("push_out", "push_in"):
        steps = wl.plan_to(GOALS["push"])
        hook, record = push_hook(wl, PUSH_STEP, push_newtons, outward=name == "push_out")
    else:
        raise SystemExit(f"unknown scenario {name!r}")
    log = wl.walk(steps, settle=1.0, before_tick=hook)
    out = {"scenario": name, **log.report().as_dict(), "fallbacks": log.fallbacks,
           "touchdowns": sorted({e[3] for e in log.events})}
    tick = np.array(log.solve_time) * 1e3
    single = np.array([ph.startswith("single") for ph in log.phase])
    out["tick_ms_median_double_support"] = float(np.median(tick[~single]))
    out["tick_ms_median_single_support"] = float(np.median(tick[single])) if single.any() else float("nan")
    if plot_dir:
        from pathlib import Path

        from escher_core.locomotion.plot import plot_walk_plan

        Path(plot_dir).mkdir(parents=True, exist_ok=True)
        out["plot"] = str(plot_walk_plan(wl.plan, wl.walker.dcm, log.t, log.com, log.dcm, log.vrp,
                                    Path(plot_dir) / f"walk_{name}.png", title=f"closed loop: {name}"))
    if record is not None:
        out["push"] = record
        i0 = int(np.searchsorted(log.t, record.get("t", np.inf)))
        err = np.linalg.norm(np.array(log.dcm[i0:]) - np.array(log.dcm_ref[i0:]), axis=1)
        out["push_peak_dcm_error_m"] = float(err.max()) if err.size else float("nan")
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default="forward,turn,sidestep,six_steps,push_out,push_in")
    ap.add_argument("--json", action="store_true", help="one JSON object per scenario")
    ap.add_argument("--step-length", type=float, default=None, help="max step length (m)")
    ap.add_argument("--single-support", type=float, default=None, help="swing time (s)")
    ap.add_argument("--double-support", type=float, default=None, help="double support time (s)")
    ap.add_argument("--push-newtons", type=float, default=PUSH_NEWTONS)
    ap.add_argument("--plot", metavar="DIR", default=None, help="write walk_<scenario>.png there")
    args = ap.parse_args()
    limits = StepLimits().with_overrides(max_length=args.step_length, single_support=args.single_support,
                                         double_support=args.double_support)
    gait = GaitParams()
    ok = True
    for name in args.only.split(","):
        r = run(name.strip(), limits, gait, args.push_newtons, args.plot)
        ok &= r["success"]
        if args.json:
            print(json.dumps(r), flush=True)
        else:
            extra = f"  push peak DCM error {r['push_peak_dcm_error_m']:.3f} m" if "push" in r else ""
            print(f"{r['scenario']:10s} success={r['success']!s:5s} fell={r['fell']!s:5s} steps={r['steps']:2d} "
                  f"dist={r['distance_m']:.3f} m  pos_err={r['final_position_error_m']:.4f} m  "
                  f"yaw_err={r['final_yaw_error_deg']:.2f} deg  dur={r['duration_s']:.2f} s  "
                  f"speed={r['mean_speed_mps']:.3f} m/s  wall={r['wall_time_s']:.1f} s  "
                  f"fallbacks={r['fallbacks']} touchdowns={r['touchdowns']}  tick median ms "
                  f"DS {r['tick_ms_median_double_support']:.2f} SS {r['tick_ms_median_single_support']:.2f}{extra}",
                  flush=True)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

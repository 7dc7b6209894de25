"""The floating-base estimator and the controller on its estimate, offline (no ROS), against the
simulator's truth: the figures of issue 15 for each sensor profile and seed.

    .venv/bin/python tools/state_estimation_accuracy.py [--profile realistic ideal] [--seeds 7 8 9]
                                                        [--duration 60] [--walk] [--json]

Per profile and seed: standing `duration` s (pelvis position drift |e(T) - e(0)|, largest
position error, tilt and heading errors, velocity rms, the share of samples whose position error
lies within 3 std of the reported covariance, horizontal CoM drift over the first 30 s), the 40 N
0.1 s push (peak and final CoM excursion), and the 15 N palm normal force on the box (true min,
max, mean). Targets: drift <= 0.01 m, tilt <= 0.5 deg, velocity rms <= 0.01 m/s, CoM drift
< 0.01 m, push final < 0.01 m, palm normal force within 15 +- 1 N.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import asdict

from escher_comms.hardware import available_profiles, evaluation


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--profile", nargs="+", default=["realistic", "ideal"],
                        help=f"sensor profiles (config/sensors_<name>.yaml): {available_profiles()}")
    parser.add_argument("--seeds", type=int, nargs="+", default=[7])
    parser.add_argument("--duration", type=float, default=60.0, help="s of standing")
    parser.add_argument("--walk", action="store_true", help="also walk 2 m forward on the estimate")
    parser.add_argument("--json", action="store_true", help="one JSON object per line")
    args = parser.parse_args(argv)
    if not (math.isfinite(args.duration) and args.duration >= 1.0):
        parser.error(f"--duration must be >= 1 s, got {args.duration}")
    try:
        for profile in args.profile:
            for seed in args.seeds:
                s = evaluation.stand(profile, seed, args.duration)
                if not args.json:
                    print(f"{profile} seed {seed}: stand {s.duration:.0f} s: position drift {s.position_drift * 1e3:.2f} mm "
                          f"(max error {s.position_error_max * 1e3:.2f} mm, {100 * s.within_3_sigma:.0f}% within 3 std), "
                          f"tilt max {math.degrees(s.tilt_error_max):.3f} deg, heading max "
                          f"{math.degrees(s.yaw_error_max):.3f} deg, velocity rms {s.velocity_rms * 1e3:.2f} mm/s, "
                          f"CoM drift (30 s) {s.com_drift_30s * 1e3:.2f} mm, fallbacks {s.fallbacks}", flush=True)
                p = evaluation.push(profile, seed)
                if not args.json:
                    print(f"  push 40 N 0.1 s: CoM peak {p.peak * 1e3:.1f} mm, after 3 s {p.final * 1e3:.2f} mm, "
                          f"pelvis z {p.pelvis_height:.3f} m, fallbacks {p.fallbacks}", flush=True)
                h = evaluation.hand_force(profile, seed)
                w = evaluation.walk(profile, seed) if args.walk else None
                if args.json:
                    print(json.dumps({"profile": profile, "seed": seed, "stand": asdict(s), "push": asdict(p),
                                      "hand": asdict(h), **({"walk": asdict(w)} if w else {})}), flush=True)
                    continue
                print(f"  palm 15 N: true F_N {h.normal_min:.2f}..{h.normal_max:.2f} N "
                      f"(mean {h.normal_mean:.2f}), fallbacks {h.fallbacks}", flush=True)
                if w is not None:
                    print(f"  walk {w.distance:.3f} m: final position error {w.position_error_final * 1e3:.2f} mm "
                          f"({100 * w.position_error_final / w.distance:.2f} %, at the start "
                          f"{w.position_error_start * 1e3:.2f} mm), heading final "
                          f"{math.degrees(w.yaw_error_final):+.3f} deg (max {math.degrees(w.yaw_error_max):.3f}), "
                          f"velocity rms {w.velocity_rms * 1e3:.2f} mm/s, finished {w.finished}, "
                          f"fallbacks {w.fallbacks}", flush=True)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())

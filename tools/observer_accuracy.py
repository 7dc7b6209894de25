"""How accurate is the eq. 5.3 hand-force observer on a recorded run? Compares each Algorithm 1
measurement (the mean F_T, F_N over the average window at a period end) with the mean of the
recorded /ground_truth hand wrench over the same window, for several CoG-acceleration fusions.

    .venv/bin/python tools/observer_accuracy.py BAG [--imu-weight -1 0.5 ...] [--crossover-hz 0.3 0 ...]

-1 is the estimator's default (the IMU weight measured in the calibration second), 0.5 the
thesis's equal fusion, 0 kinematics only, 1 IMU only; --crossover-hz the frequency below which the
CoG acceleration follows the IMU (0 = the fusion alone; default: config/friction_estimator.yaml's). Needs a bag recorded with /ground_truth/*
(escher demo --record PATH records it). Prints, per setting, mu_s and the rms / largest errors
of F_T (N), F_N (N) and F_T / F_N over the measurements.
"""
from __future__ import annotations

import argparse
import math
import sys

import numpy as np

from escher_core import messages, topics
from escher_core.bag import BagError, BagReader
from escher_core.friction.config import EstimatorConfig
from escher_core.friction.offline import OfflineError, rerun
from escher_core.friction.run import DIRECTIONS
from escher_core.model.robot_model import RobotModel


def ground_truth(reader: BagReader, hand: str) -> np.ndarray:
    """Rows (t s, f_x, f_y, f_z N) of the recorded ground-truth wrench of `hand` (palm frame)."""
    topic = topics.absolute(topics.ground_truth_hand(hand, "wrench"))
    rows = [(messages.stamp_seconds(m), m.wrench.force.x, m.wrench.force.y, m.wrench.force.z)
            for _, _, m in reader.messages([topic])]
    if not rows:
        raise OfflineError(f"the bag has no {topic}: record with /{topics.GROUND_TRUTH}/*")
    return np.array(rows)


def errors(run, truth: np.ndarray) -> np.ndarray:
    """Rows (F_T error, F_N error, mu error) of each measurement against the truth's window mean."""
    axis, window = DIRECTIONS[run.request.direction], run.request.average_window
    rows = []
    for m in run.result.measurements:
        sel = (truth[:, 0] > m.t - window + 1e-9) & (truth[:, 0] <= m.t + 1e-9)
        if not sel.any():
            continue
        f = truth[sel, 1:].mean(axis=0)
        f_t, f_n = float(f @ axis), float(f[2])
        rows.append((m.f_t - f_t, m.f_n - f_n, m.f_t / m.f_n - f_t / f_n))
    return np.array(rows)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bag")
    parser.add_argument("--imu-weight", type=float, nargs="+", default=[-1.0, 0.5])
    parser.add_argument("--crossover-hz", type=float, nargs="+", default=[None])
    args = parser.parse_args(argv)
    model = RobotModel()
    try:
        with BagReader(args.bag) as reader:
            for setting, crossover in ((w, c) for w in args.imu_weight for c in args.crossover_hz):
                config = EstimatorConfig.load().observer(setting, crossover_hz=crossover)
                run, rec = rerun(reader.messages_present, model, config)
                e = errors(run, ground_truth(reader, rec.request.hand))
                rms, worst = np.sqrt((e ** 2).mean(axis=0)), np.abs(e).max(axis=0)
                weight = ", ".join(f"{w:.3f}" for w in run.observer.cog.imu_weight)
                print(f"imu_weight {setting:+.2f} (used: {weight}), crossover {config.crossover_hz:g} Hz: mu_s {run.result.mu_s:.5f} | over "
                      f"{len(e)} measurements: F_T rms {rms[0]:.4f} max {worst[0]:.4f} N, F_N rms {rms[1]:.4f} "
                      f"max {worst[1]:.4f} N, mu rms {rms[2]:.5f} max {worst[2]:.5f}")
    except (BagError, ValueError) as err:
        print(f"observer_accuracy: error: {err}", file=sys.stderr)
        return 1
    return 0 if math.isfinite(run.result.mu_s) else 1


if __name__ == "__main__":
    sys.exit(main())

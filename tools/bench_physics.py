#!/usr/bin/env python3
"""Physics steps per second of the ESCHER humanoid alone (issue 2, Benchmark). Prints medians.

    .venv/bin/python tools/bench_physics.py [--steps 2000] [--trials 5] [--scenario standing]
                                            [--solver-iterations N]   (box scenario: stick-slip solver)

Each configuration runs `trials` runs of `steps` physics steps at 1 kHz with the robot standing in
joint hold (the efforts come from EscherWorld.joint_hold_efforts, a stand-in for the controller):
- step:            joint_hold_efforts() + step()
- step+sensors:    also what the comms manager reads every tick: state(), both ankle_wrench(), imu()
- step+sensors+gt: also ground_truth() (palm contacts, CoM) every tick
Target (issue 2): >= 2000 steps/s for the humanoid alone. On a shared machine the wall-clock rate
depends on the other load; steps per CPU-second of this process is printed too.
"""
from __future__ import annotations

import argparse
import statistics
import time

from escher_comms.hardware import EscherWorld


def run(world: EscherWorld, steps: int, sensors: bool, truth: bool) -> tuple[float, float]:
    """(steps per wall-clock second, steps per CPU second of this process) of one run."""
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(steps):
        world.step(world.joint_hold_efforts())
        if sensors:
            world.state()
            world.ankle_wrench("left")
            world.ankle_wrench("right")
            world.imu()
        if truth:
            world.ground_truth()
    return steps / (time.perf_counter() - t0), steps / max(time.process_time() - c0, 1e-9)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--trials", type=int, default=5)
    ap.add_argument("--scenario", default="standing")
    ap.add_argument("--solver-iterations", type=int, default=None,
                    help="PyBullet solver iterations with the box (default: stick_slip's)")
    a = ap.parse_args()
    world = EscherWorld(a.scenario, solver_iterations=a.solver_iterations)
    run(world, 200, True, True)  # warm up, settle
    print(f"EscherWorld({a.scenario!r}), 1 kHz, {a.trials} x {a.steps} steps, medians "
          "(configurations interleaved so machine load hits all alike):")
    configs = (("step", False, False), ("step+sensors", True, False),
               ("step+sensors+gt", True, True))
    rates: dict[str, list[tuple[float, float]]] = {label: [] for label, _, _ in configs}
    for _ in range(a.trials):
        for label, sensors, truth in configs:
            world.reset(world.scenario.initial_posture)
            rates[label].append(run(world, a.steps, sensors, truth))
    for label, _, _ in configs:
        med = statistics.median(r[0] for r in rates[label])
        cpu = statistics.median(r[1] for r in rates[label])
        print(f"  {label:<16} {med:8.0f} steps/s wall ({1e6 / med:6.1f} us/step, "
              f"{med / 1000.0:4.2f}x real time at 1 kHz); {cpu:8.0f} steps per CPU-second")
    world.close()


if __name__ == "__main__":
    main()

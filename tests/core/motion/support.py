"""Shared helpers of the motion manager tests (no tests here). Hands are the contact names."""
from __future__ import annotations

import numpy as np

from escher_core.motion import MotionCode, MotionConfig, MotionInputs, MotionManager

# ESCHER's soles (0.22 m x 0.12 m, escher.urdf) side by side on the ground, centres (0.03, +-0.10):
# a 0.22 m x 0.32 m support rectangle, x in [-0.08, 0.14], y in [-0.16, 0.16]
FEET = np.array([[0.14, 0.16], [-0.08, 0.16], [-0.08, 0.04], [0.14, 0.04],
                 [0.14, -0.04], [-0.08, -0.04], [-0.08, -0.16], [0.14, -0.16]])
SOLES = {"left_foot": (0.03, 0.10, 0.0), "right_foot": (0.03, -0.10, 0.0)}
RIGHT_PALM = (0.45, -0.25, 0.8)        # on a table top: the palm frame's z (the normal) up
LEFT_PALM = (0.0, 0.3, 0.8)
DT = 0.001


def frames(right_palm=RIGHT_PALM, **moved) -> dict:
    """{contact: (position, rotation)}: soles flat on the ground, palms on horizontal surfaces."""
    pos = {**SOLES, "left_hand": LEFT_PALM, "right_hand": right_palm, **moved}
    return {c: (np.array(p, dtype=float), np.eye(3)) for c, p in pos.items()}


FRAMES = frames()


def inputs(dcm=(0.03, 0.0), speeds=(0.0, 0.0), quat=(0.0, 0.0, 0.0, 1.0), right_palm=RIGHT_PALM, com=None):
    """One tick's inputs; the CoM is at the DCM (a robot at rest) unless given."""
    return MotionInputs(dcm=dcm, com=dcm if com is None else com,
                        contact_frames=FRAMES if right_palm == RIGHT_PALM else frames(right_palm),
                        hand_speeds={"left_hand": speeds[0], "right_hand": speeds[1]}, base_orientation=quat)


class Clock:
    """Ticks a MotionManager at 1 kHz of sim time."""

    def __init__(self, mm: MotionManager, t0: float = 0.0):
        self.mm, self.t = mm, t0
        self.last = mm.tick(self.t, inputs())

    def run(self, duration: float, inp=None, until=None):
        """Tick for `duration` s (or until until(out) holds); returns the outputs."""
        outs = []
        n = int(round(duration / DT))
        for _ in range(n):
            self.t = round(self.t + DT, 9)
            self.last = self.mm.tick(self.t, inp if inp is not None else inputs())
            outs.append(self.last)
            if until is not None and until(self.last):
                break
        return outs


def ok(reply):
    assert reply.success and reply.code == MotionCode.OK, reply
    return reply.message


def new_manager(**overrides):
    mm = MotionManager(MotionConfig.load(**overrides))
    return mm, Clock(mm)


def trigger_fall(clock: Clock):
    clock.run(0.2, inputs(dcm=(0.40, 0.0)))
    assert clock.mm.behavior == "fall"


# how each reachable behavior is reached from stand_prep
PATHS = {
    "stand_prep": [],
    "idle": ["idle"],
    "stand": ["stand"],
    "stand_manipulate": ["stand", "stand_manipulate"],
    "stand_cartesian_teleop": ["stand", "stand_cartesian_teleop"],
    "multi_contact": ["stand", "stand_manipulate", "<contact>"],
    "freeze": ["stand", "freeze"],
    "freeze_manipulate": ["stand", "stand_manipulate", "freeze_manipulate"],
    "soft_stop": ["stand", "soft_stop"],
    "fall": ["stand", "<fall>"],
    "walk": ["stand", "walk"],
    "walk_manipulate": ["stand", "stand_manipulate", "walk_manipulate"],
    "step": ["stand", "step"],
    "step_manipulate": ["stand", "stand_manipulate", "step_manipulate"],
}


def drive(target: str, **overrides):
    """A manager (and its clock) in behavior `target`, with the robot standing still."""
    mm, clock = new_manager(**overrides)
    clock.run(0.05)
    for step in PATHS[target]:
        if step == "<contact>":
            ok(mm.set_contact("right_hand", True, 15.0))
        elif step == "<fall>":
            trigger_fall(clock)
        else:
            ok(mm.request_behavior(step))
        clock.run(0.6)     # longer than min_stand_time, shorter than a hand loading
    assert mm.behavior == target
    return mm, clock

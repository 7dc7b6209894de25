"""Walking in the pure-Python closed loop: PyBullet 1 kHz physics, MomentumController at 1 kHz with
the swing-foot task, the Walker's force-limit ramps and sensed touchdowns (issue 13 acceptance
walks; tools/walk_closed_loop.py prints the same measurements)."""
import math

import numpy as np
import pybullet as p
import pytest

from escher_core.locomotion.acceptance import GOALS, PUSH_DURATION, PUSH_NEWTONS, PUSH_STEP, SIX_STEPS
from escher_core.locomotion.closed_loop import standing_walking_loop
from escher_core.locomotion.report import POSITION_TOLERANCE, YAW_TOLERANCE
from escher_core.model.names import CONTACT_FRAMES, foot
from escher_core.rotations import yaw_of
from escher_core.sim.world import EscherWorld

pytestmark = pytest.mark.slow


def standing_world() -> EscherWorld:
    return EscherWorld("standing", physics_rate=1000.0)

LANDING_TOLERANCE = 0.02      # m: a sole lands this close to its footstep (and 2 deg)


def _landings(wl):
    """Hook recording each sole's true pose (x, y, yaw) at its sensed touchdown."""
    got = {}

    def hook(k, cmd):
        for _, step, _kind in (e for e in cmd.events if e[0] == "touchdown"):
            s = wl.plan.steps[step]
            pos, R = wl.world.frame_pose(CONTACT_FRAMES[foot(s.side)])
            got[step] = (pos, yaw_of(R))
    return hook, got


def _check(wl, log, steps, got):
    r = log.report()
    assert not r.fell and r.finished
    assert r.final_position_error_m <= POSITION_TOLERANCE, r
    assert r.final_yaw_error_deg <= YAW_TOLERANCE, r
    assert log.fallbacks == 0
    assert sorted(got) == list(range(len(steps)))
    for k, s in enumerate(steps):
        pos, yaw = got[k]
        assert math.hypot(pos[0] - s.x, pos[1] - s.y) < LANDING_TOLERANCE, f"step {k} landed at {pos}, planned {s}"
        assert abs(math.degrees(math.remainder(yaw - s.yaw, 2 * math.pi))) < 2.0
    return r


def test_walks_2_m_forward_at_a_quarter_metre_per_second():
    wl = standing_walking_loop(standing_world())
    steps = wl.plan_to(GOALS["forward"])
    hook, got = _landings(wl)
    log = wl.walk(steps, before_tick=hook)
    r = _check(wl, log, steps, got)
    assert r.distance_m == pytest.approx(2.0, abs=POSITION_TOLERANCE)
    assert r.mean_speed_mps >= 0.25, r


@pytest.mark.parametrize("goal", ["turn", "sidestep"])
def test_turns_90_deg_and_sidesteps_0_5_m(goal):
    wl = standing_walking_loop(standing_world())
    steps = wl.plan_to(GOALS[goal])
    hook, got = _landings(wl)
    _check(wl, wl.walk(steps, before_tick=hook), steps, got)


def test_explicit_six_step_list():
    wl = standing_walking_loop(standing_world())
    steps = wl.footsteps(SIX_STEPS)
    hook, got = _landings(wl)
    _check(wl, wl.walk(steps, before_tick=hook), steps, got)


def test_60_N_lateral_push_in_single_support():
    wl = standing_walking_loop(standing_world())
    steps = wl.plan_to(GOALS["push"])
    pushed = {}

    def hook(k, cmd):
        if pushed or cmd.steps_done != PUSH_STEP or not cmd.phase.startswith("single"):
            return
        tm = wl.plan.timings[PUSH_STEP]
        if cmd.t_plan >= tm.lift + 0.3 * (tm.touch - tm.lift):
            stance = cmd.phase.rsplit("_", 1)[1]
            # outwards, over the stance foot's outer edge
            f = PUSH_NEWTONS if stance == "left" else -PUSH_NEWTONS
            wl.world.apply_wrench("pelvis", [0.0, f, 0.0], duration=PUSH_DURATION)
            pushed["t"] = wl.world.time
    log = wl.walk(steps, before_tick=hook)
    r = log.report()
    assert pushed, "the push was never applied"
    assert not r.fell and r.finished and log.fallbacks == 0
    assert r.final_position_error_m <= POSITION_TOLERANCE and r.final_yaw_error_deg <= YAW_TOLERANCE, r
    t = np.array(log.t)
    err = np.linalg.norm(np.array(log.dcm) - np.array(log.dcm_ref), axis=1)
    before = err[(t > pushed["t"] - 2.0) & (t < pushed["t"])].max()
    after = err[(t >= pushed["t"]) & (t < pushed["t"] + 1.0)].max()
    assert after > 1.5 * before, f"the push barely moved the DCM (error {before:.4f} -> {after:.4f} m)"


def test_a_foot_meeting_a_raised_plate_early_becomes_a_contact():
    """A 15 mm plate where the third footstep lands (the plan assumes flat ground): the foot is
    loaded before its planned touchdown, the F/T load ends the swing early and the robot walks on."""
    wl = standing_walking_loop(standing_world())
    steps = wl.plan_to(GOALS["push"])
    s = steps[2]
    c = wl.world.client
    half = [0.2, 0.1, 0.0075]
    plate = p.createMultiBody(0.0, p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=c),
                              basePosition=[s.x, s.y, half[2]], physicsClientId=c)
    p.changeDynamics(plate, -1, lateralFriction=1.0, physicsClientId=c)
    hook, got = _landings(wl)
    log = wl.walk(steps, before_tick=hook)
    kinds = {step: kind for _t, _what, step, kind in log.events}
    assert kinds[2] == "early", kinds
    assert got[2][0][2] == pytest.approx(2 * half[2], abs=0.004)        # the sole rests on the plate
    r = log.report()
    assert not r.fell and r.finished and log.fallbacks == 0

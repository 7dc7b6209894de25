"""Contact schedule and touchdown handling of the Walker (escher_core.locomotion.walker)."""
import numpy as np
import pytest

from escher_core.locomotion.footsteps import Footstep, LATERAL_SIGN, Pose2D, Stance, StepLimits
from escher_core.locomotion.gait import GaitParams, WalkPlan
from escher_core.locomotion.planner import plan_footsteps
from escher_core.locomotion.walker import DONE, DOUBLE_SUPPORT, SINGLE_SUPPORT, FootSensing, TouchdownParams, Walker

LIMITS, GAIT = StepLimits(), GaitParams()
DT = 1e-3


def _plan(goal=Pose2D(0.6, 0.0, 0.0)):
    f = Pose2D(0.0, 0.0, 0.0)
    stance = Stance({s: Footstep.at(s, f.offset(LATERAL_SIGN[s] * 0.1)) for s in ("left", "right")})
    return WalkPlan.build(plan_footsteps(goal, stance, LIMITS), stance, [-0.02, 0.0, 1.0], LIMITS, GAIT)


def _sense_as_planned(walker, t):
    """What the feet feel if they follow the plan: loaded when on the ground, high in the air."""
    tau = walker.plan_time(t)
    k = walker.plan.swinging(tau)
    air = walker.plan.steps[k].side if k is not None else None
    force = {s: (0.0 if s == air else 400.0) for s in ("left", "right")}
    height = {s: (0.05 if s == air else 0.0) for s in ("left", "right")}
    return FootSensing(force, height)


def _run(walker, sense, t_end):
    out, t = [], walker.t_start
    while t < t_end:
        out.append((t, walker.update(t, sense(walker, t))))
        t = round(t + DT, 9)
    return out


def test_force_limits_ramp_around_every_swing():
    plan = _plan()
    walker = Walker(plan, t_start=2.0)
    log = _run(walker, _sense_as_planned, 2.0 + plan.duration + 0.5)
    for f in ("left_foot", "right_foot"):
        w = np.array([c.contact_weights[f] for _, c in log])
        assert np.max(np.abs(np.diff(w))) < 2.5 * DT / GAIT.ramp_down     # no jump: a ramp
        assert w.min() == 0.0 and w[0] == 1.0 and w[-1] == 1.0
    for t, c in log:
        for f, sample in c.swing.items():
            assert c.contact_weights[f] == 0.0                      # in the air: no force allowed
    phases = [c.phase for _, c in log]
    assert phases[0] == DOUBLE_SUPPORT and phases[-1] == DONE
    assert set(phases) == {DOUBLE_SUPPORT, SINGLE_SUPPORT["left"], SINGLE_SUPPORT["right"], DONE}
    assert log[-1][1].steps_done == len(plan.steps) == log[-1][1].steps_planned
    kinds = [e[2] for _, c in log for e in c.events]
    assert kinds == ["planned"] * len(plan.steps)


def test_early_touchdown_makes_the_foot_a_contact():
    plan = _plan()
    tm = plan.timings[0]
    walker = Walker(plan, t_start=0.0)
    early = round(tm.lift + 0.7 * (tm.touch - tm.lift), 9)
    side = plan.steps[0].side

    def sense(w, t):
        s = _sense_as_planned(w, t)
        if early <= t < tm.touch:
            s.normal_force[side] = 120.0              # the ground is higher than planned
        return s
    log = _run(walker, sense, tm.touch + 0.05)
    events = [(t, e) for t, c in log for e in c.events]
    assert events[0][1] == ("touchdown", 0, "early") and events[0][0] == pytest.approx(early)
    after = [c for t, c in log if t > early]
    foot = f"{side}_foot"
    assert all(foot not in c.swing for c in after)
    w = [c.contact_weights[foot] for c in after]
    assert w[0] > 0.0 and np.all(np.diff(w) >= 0.0)           # ramps up from the touchdown on


def test_early_height_is_not_a_touchdown_but_load_is():
    """Before the planned touchdown only the F/T load counts (the sole may pass near the ground)."""
    plan = _plan()
    tm = plan.timings[0]
    walker = Walker(plan, t_start=0.0)
    side = plan.steps[0].side

    def sense(w, t):
        s = _sense_as_planned(w, t)
        s.sole_height[side] = 0.001
        return s
    log = _run(walker, sense, tm.touch + 0.01)
    events = [(t, e) for t, c in log for e in c.events]
    assert events == [(pytest.approx(tm.touch), ("touchdown", 0, "planned"))]


def test_late_touchdown_holds_the_plan_and_probes_down():
    plan = _plan()
    tm = plan.timings[0]
    prm = TouchdownParams()
    walker = Walker(plan, t_start=0.0, touchdown=prm)
    side = plan.steps[0].side
    contact_at = tm.touch + 0.1

    def sense(w, t):
        s = _sense_as_planned(w, t)
        if t < contact_at:
            s.normal_force[side], s.sole_height[side] = 0.0, 0.02      # the ground is lower
        else:
            s.normal_force[side], s.sole_height[side] = 300.0, -0.01
        return s
    log = dict(_run(walker, sense, contact_at + 0.2))
    mid = log[round(tm.touch + 0.05, 9)]
    assert mid.t_plan == pytest.approx(tm.touch)                          # plan clock held
    sample = mid.swing[f"{side}_foot"]
    assert sample.position[2] == pytest.approx(plan.steps[0].z - prm.probe_speed * 0.05, abs=2e-3)
    assert sample.velocity[2] < 0.0
    events = [e for c in log.values() for e in c.events]
    assert events == [("touchdown", 0, "late")]
    assert walker._wait == pytest.approx(0.1, abs=2e-3)
    # the DCM reference waits too: after the touchdown it is the plan's, 0.1 s later
    t = contact_at + 0.15
    np.testing.assert_allclose(walker.dcm.sample(t).xi, plan.dcm.sample(t - walker._wait).xi, atol=1e-12)


def test_a_foot_that_never_lands_is_forced_after_max_delay():
    plan = _plan()
    tm = plan.timings[0]
    prm = TouchdownParams(max_delay=0.15)
    walker = Walker(plan, t_start=0.0, touchdown=prm)
    side = plan.steps[0].side

    def sense(w, t):
        s = _sense_as_planned(w, t)
        s.normal_force[side], s.sole_height[side] = 0.0, 0.1
        return s
    log = _run(walker, sense, tm.touch + 0.3)
    events = [(t, e) for t, c in log for e in c.events]
    assert events[0][1] == ("touchdown", 0, "forced")
    assert events[0][0] == pytest.approx(tm.touch + 0.15, abs=2e-3)

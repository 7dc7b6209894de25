"""WalkRunner (escher_core.locomotion.runner): a requested footstep list starts on the first tick
at or after its start time, hands the controller its walk references each tick, and says how far
it got; refusals and aborts say why. The real controller on a real standing state (no physics
stepping here: tests/core/locomotion/test_walk_closed_loop.py walks)."""
import numpy as np
import pytest

from escher_core.control import MomentumController
from escher_core.locomotion.footsteps import Pose2D, StepLimits
from escher_core.locomotion.planner import plan_footsteps
from escher_core.locomotion.runner import WalkRequest, WalkRunner, WalkState, stance_from_model
from escher_core.locomotion.walker import DOUBLE_SUPPORT, STANDING
from escher_core.sim.world import EscherWorld

FORCES = {"left": 380.0, "right": 380.0}


@pytest.fixture(scope="module")
def standing_state():
    with EscherWorld("standing", physics_rate=1000.0) as w:
        for _ in range(300):
            w.step(w.joint_hold_efforts())
        st = w.state()
        return st.q.copy(), st.v.copy(), st.time


@pytest.fixture
def ctrl(standing_state):
    q, v, t = standing_state
    c = MomentumController()
    c.activate(q, v, t)
    c.model.update(q, v)
    return c


def _steps(ctrl, goal=Pose2D(0.6, 0.0, 0.0)):
    return tuple(plan_footsteps(goal, stance_from_model(ctrl.model), StepLimits()))


def test_a_walk_starts_on_its_start_time_and_drives_the_controller(ctrl, standing_state):
    t0 = standing_state[2]
    runner = WalkRunner()
    steps = _steps(ctrl)
    assert runner.request(WalkRequest(7, steps, t0 + 0.01)).state == WalkState.WAITING
    s = runner.tick(ctrl, t0, FORCES)
    assert s.state == WalkState.WAITING and s.phase == STANDING and not runner.walking
    assert ctrl.tasks["dcm"].reference.__class__.__name__ == "ComTrajectory"
    s = runner.tick(ctrl, t0 + 0.01, FORCES)
    assert (s.state, s.phase, s.steps_done, s.steps_planned) == (WalkState.WALKING, DOUBLE_SUPPORT, 0, len(steps))
    assert s.t_start == pytest.approx(t0 + 0.01) and s.plan_id == 7
    assert ctrl.tasks["dcm"].reference is runner.walker.dcm           # the DCM task follows the plan
    # the plan starts from the model's stance and CoM; its footsteps are the request's on that ground
    assert runner.plan.stance0 == stance_from_model(ctrl.model)
    np.testing.assert_allclose(runner.walker.dcm.sample(t0 + 0.01).com[:2], ctrl.model.com[:2], atol=1e-9)
    assert [(p.x, p.y, p.yaw) for p in runner.plan.steps] == [(p.x, p.y, p.yaw) for p in steps]
    # a second request while walking is refused and changes nothing
    refused = runner.request(WalkRequest(8, steps, t0))
    assert refused.state == WalkState.FAILED and "being walked" in refused.message
    assert runner.status.plan_id == 7
    # just before the first lift-off the lifting foot's force limit is ramping down
    lift = runner.plan.timings[0].lift
    side = runner.plan.steps[0].side
    runner.tick(ctrl, t0 + 0.01 + lift - 0.01, FORCES)
    assert 0.0 < ctrl.contacts[f"{side}_foot"].weight < 1.0
    s = runner.abort(ctrl, "test")
    assert s.state == WalkState.FAILED and "test" in s.message and not runner.walking
    assert all(t.reference is None for name, t in ctrl.tasks.items() if name.startswith("swing_foot."))


def test_a_late_request_starts_at_once_and_says_so(ctrl, standing_state):
    t0 = standing_state[2]
    runner = WalkRunner()
    runner.request(WalkRequest(1, _steps(ctrl), t0 - 0.05))
    s = runner.tick(ctrl, t0, FORCES)
    assert s.state == WalkState.WALKING and "late" in s.message


def test_no_walk_without_the_controller_balancing_or_without_steps(ctrl, standing_state):
    t0 = standing_state[2]
    runner = WalkRunner()
    assert runner.request(WalkRequest(2, (), t0)).state == WalkState.FAILED
    runner.request(WalkRequest(3, _steps(ctrl), t0))
    ctrl.deactivate()
    s = runner.tick(ctrl, t0, FORCES)
    assert s.state == WalkState.FAILED and "joint hold" in s.message and not runner.walking


def test_a_walk_requested_while_the_controller_takes_over_waits_one_tick(ctrl, standing_state):
    """The plan arrives in the tick the handover activates the controller: it starts at the next
    tick instead of being aborted; without a takeover it is aborted."""
    t0 = standing_state[2]
    runner = WalkRunner()
    runner.request(WalkRequest(4, _steps(ctrl), t0))
    q, v, _ = standing_state
    ctrl.deactivate()
    s = runner.controller_inactive(ctrl, taking_over=True)
    assert s.state == WalkState.WAITING and runner.pending is not None
    ctrl.activate(q, v, t0)
    s = runner.tick(ctrl, t0 + 0.001, FORCES)
    assert s.state == WalkState.WALKING and s.plan_id == 4
    s = runner.controller_inactive(ctrl, taking_over=True)      # a running walk is never kept
    assert s.state == WalkState.FAILED and "joint hold" in s.message and not runner.walking
    runner.request(WalkRequest(5, _steps(ctrl), t0))
    s = runner.controller_inactive(ctrl, taking_over=False)
    assert s.state == WalkState.FAILED and "joint hold" in s.message and runner.pending is None

"""The handover between joint hold and the controller (handover.py), with the real controller on
a real standing state; wall time is an injected clock."""
import numpy as np
import pytest

from escher_core.control import MomentumController
from escher_core.control.handover import Handover, Mode
from escher_core.control.tasks import Task


class Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


@pytest.fixture
def setup(model, config, box_state):
    clock = Clock()
    ctrl = MomentumController(model, config)
    ctrl.set_posture_reference("hand_on_box")
    return Handover(ctrl.config, wall_clock=clock), ctrl, clock, box_state


def test_without_a_motion_manager_it_takes_over_after_the_settle_times(setup):
    h, ctrl, clock, (q, v, t) = setup
    settle, wall = ctrl.config.settle_time, ctrl.config.settle_wall_time
    h.on_joint_state(t)                                        # the first joint state, odometry not there yet
    assert h.command(ctrl, q, v, t + settle - 1e-3).mode is Mode.SILENT     # sim time not yet
    clock.now += wall + 0.1
    assert h.command(ctrl, q, v, t + settle - 1e-3).mode is Mode.SILENT
    clock.now -= 0.2
    first = h.command(ctrl, q, v, t + settle)
    assert first.mode is Mode.SILENT and not h.took_over                    # wall time not yet
    clock.now += 0.2
    first = h.command(ctrl, q, v, t + settle)
    assert first.mode is Mode.CONTROL and first.event == "taking over from joint hold"
    assert ctrl.active and h.took_over and not first.result.fallback
    np.testing.assert_allclose(ctrl.com_reference, ctrl.model.com_position(q), atol=1e-12)
    again = h.command(ctrl, q, v, t + settle + 1e-3)
    assert again.mode is Mode.CONTROL and again.event is None


def test_the_settle_time_is_read_from_the_config_at_every_joint_state(setup):
    h, ctrl, clock, (q, v, t) = setup
    clock.now += 1e3
    h.on_joint_state(t)
    ctrl.set_parameter("settle_time", 5.0)
    assert h.command(ctrl, q, v, t + 2.0).mode is Mode.SILENT
    ctrl.set_parameter("settle_time", 1.5)
    assert h.command(ctrl, q, v, t + 2.0).mode is Mode.CONTROL


def test_a_motion_manager_decides_once_it_has_spoken(setup):
    h, ctrl, clock, (q, v, t) = setup
    h.on_controller_active(False)
    ctrl.set_contact_set(["left_foot", "right_foot"], [1.0, 1.0])
    h.on_contact_set()
    assert h.command(ctrl, q, v, t).mode is Mode.SILENT                     # before any takeover: silent
    h.on_controller_active(True)
    assert h.command(ctrl, q, v, t).mode is Mode.CONTROL                    # no settle time then
    h.on_controller_active(False)
    hold = h.command(ctrl, q, v, t + 0.01)
    assert hold.mode is Mode.HOLD and hold.event == "joint hold requested: controller inactive"
    assert not ctrl.active and not hold.result.active and hold.result.qp_status == "inactive"
    h.on_controller_active(True)
    ctrl.set_contact_set([], [])                                            # an empty contact set: hold
    assert h.command(ctrl, q, v, t + 0.02).mode is Mode.HOLD
    ctrl.set_contact_set(["left_foot", "right_foot"], [1.0, 1.0])
    back = h.command(ctrl, q, v, t + 0.03)
    assert back.mode is Mode.CONTROL and back.event == "taking over from joint hold"


def test_a_malformed_state_raises_and_changes_nothing(setup):
    h, ctrl, clock, (q, v, t) = setup
    h.on_controller_active(True)
    ctrl.set_contact_set(["left_foot", "right_foot"], [1.0, 1.0])
    bad = q.copy()
    bad[3:7] = [0.0, 0.0, 0.0, 3.0]
    with pytest.raises(ValueError, match="quaternion"):
        h.command(ctrl, bad, v, t)
    assert not ctrl.active and not h.took_over


class Broken(Task):
    name = "broken"

    def columns(self, layout):
        return layout.qdd_cols

    def term(self, ctx):
        raise RuntimeError("a bug in a task")


def test_a_failing_tick_sends_the_joint_pd_flagged_as_fallback(setup):
    h, ctrl, clock, (q, v, t) = setup
    h.on_controller_active(True)
    ctrl.set_contact_set(["left_foot", "right_foot"], [1.0, 1.0])
    ctrl.tasks["broken"] = Broken()
    cmd = h.command(ctrl, q, v, t)
    assert cmd.mode is Mode.HOLD and cmd.result.fallback and "a bug in a task" in cmd.error
    assert np.all(np.abs(cmd.result.tau) <= ctrl.model.effort_limits)
    np.testing.assert_allclose(cmd.result.tau, ctrl.hold_command(q, v).tau)

"""MomentumController (controller.py): the fallback, input validation, the dynamic contact set and
the task list that step() iterates over."""
import numpy as np
import pytest

from escher_core.control.tasks import CostTerm, Task

from .helpers import controller_on_box


def test_failed_solve_falls_back_to_previous_command_then_joint_pd(box_state):
    q, v, t = box_state
    ctrl = controller_on_box(box_state)
    good = ctrl.step(q, v, t)
    assert not good.fallback
    ctrl.set_parameter("qp.max_iter", 1)
    ctrl.set_parameter("fallback.hold_ticks", 2)
    first = ctrl.step(q, v, t)
    assert first.fallback and "previous command" in first.message
    np.testing.assert_array_equal(first.tau, good.tau)
    ctrl.step(q, v, t)
    third = ctrl.step(q, v, t)
    assert third.fallback and "joint PD" in third.message
    assert np.all(np.isfinite(third.tau)) and np.all(np.abs(third.tau) <= ctrl.model.effort_limits)


def test_bad_inputs_are_rejected_and_change_nothing(box_state):
    ctrl = controller_on_box(box_state)
    before = dict(ctrl.contact_weights)
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        ctrl.set_contact_weights({"right_hand": 1.5})
    with pytest.raises(ValueError, match="unknown contact"):
        ctrl.set_contact_weights({"nose": 1.0})
    assert ctrl.contact_weights == before
    with pytest.raises(ValueError, match=r"friction.right_hand = -0.1 is not accepted: it must be a finite number "
                                         r">= 0.0 and < 10.0"):
        ctrl.set_friction("right_hand", -0.1)
    assert ctrl.contacts["right_hand"].mu == pytest.approx(0.2)
    with pytest.raises(ValueError, match="unknown hand 'middle'; accepted: left_hand, right_hand"):
        ctrl.set_hand_wrench("middle", [0, 0, 1])
    with pytest.raises(ValueError, match="unknown hand 'right'"):       # one spelling: the contact name
        ctrl.set_hand_wrench("right", [0, 0, 1])
    with pytest.raises(ValueError, match="unknown contact 'left'"):
        ctrl.set_friction("left", 0.3)
    with pytest.raises(ValueError, match="finite"):
        ctrl.set_hand_wrench("left_hand", [0, 0, np.nan])
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        ctrl.set_hand_task_weight("right_hand", 2.0)
    assert ctrl.contacts["right_hand"].task_scale == 1.0
    with pytest.raises(ValueError, match="38 entries"):
        ctrl.set_posture_reference(np.zeros(5))
    with pytest.raises(ValueError, match="unknown momentum_controller parameter 'weights.nonsense'; accepted: "):
        ctrl.set_parameter("weights.nonsense", 1.0)
    with pytest.raises(ValueError, match="weights.contact = 'heavy' is not accepted: it must be a finite number >= 0"):
        ctrl.set_parameter("weights.contact", "heavy")
    assert ctrl.config.weights.contact == 1000.0


def test_the_contact_set_changes_from_tick_to_tick(box_state):
    """Contacts come and go by their loading weight alone: the QP layout follows, the weight caps
    the contact's force (a force-limit ramp), an unloaded contact carries nothing."""
    q, v, t = box_state
    ctrl = controller_on_box(box_state, hand_weight=0.0)
    ctrl.set_hand_wrench("right_hand", [0.0, 0.0, 100.0])
    feet = ctrl.step(q, v, t)
    assert feet.contacts == ["left_foot", "right_foot"] and not feet.fallback
    ctrl.set_contact_set(["left_foot", "right_foot", "right_hand"], [1.0, 1.0, 0.3])
    three = ctrl.step(q, v, t)
    assert three.contacts == ["left_foot", "right_foot", "right_hand"] and not three.fallback
    assert three.rho["right_hand"].sum() == pytest.approx(0.3 * ctrl.contacts["right_hand"].max_force, rel=1e-3)
    ctrl.set_contact_set(["right_foot", "right_hand"], [1.0, 1.0])          # the left foot lifts off
    two = ctrl.step(q, v, t)
    assert two.contacts == ["right_foot", "right_hand"] and "left_foot" not in two.wrenches
    with pytest.raises(ValueError, match="unknown contact 'left_knee'; accepted: left_foot, right_foot"):
        ctrl.set_contact_set(["left_foot", "left_knee"], [1.0, 1.0])
    assert ctrl.contact_weights == {"left_foot": 0.0, "right_foot": 1.0, "left_hand": 0.0, "right_hand": 1.0}
    assert set(ctrl._qps) == {("left_foot", "right_foot"), ("left_foot", "right_foot", "right_hand"),
                              ("right_foot", "right_hand")}


class NeckYawTask(Task):
    """A task written against the interface only: the neck yaws at 5 rad/s^2 (a 'look' task)."""

    name = "neck_yaw"

    def columns(self, layout):
        return np.array([6 + self.joint])

    def term(self, ctx):
        return CostTerm(self.columns(ctx.layout), np.ones((1, 1)), np.array([5.0]), 100.0)


def test_a_new_task_is_summed_by_step_without_any_change_to_it(box_state):
    q, v, t = box_state
    plain = controller_on_box(box_state).step(q, v, t)
    ctrl = controller_on_box(box_state)
    task = NeckYawTask()
    task.joint = ctrl.model.joint_names.index("neck_yaw")
    ctrl.tasks[task.name] = task              # what one line in tasks.TASKS does for every controller
    res = ctrl.step(q, v, t)
    assert abs(plain.qdd[6 + task.joint]) < 1.0
    assert res.qdd[6 + task.joint] == pytest.approx(5.0, abs=0.05) and not res.fallback

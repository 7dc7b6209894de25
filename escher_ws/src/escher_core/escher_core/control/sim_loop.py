"""Pure-Python closed loop: EscherWorld physics + MomentumController, no ROS (tests, benches).

    loop = ClosedLoop(EscherWorld("standing"), MomentumController())
    loop.hold(0.3)                 # joint hold (stand-prep), then
    loop.handover()                # the controller takes over, holding the current CoM
    loop.run(2.0, on_tick=...)     # control at the physics rate (one QP per physics step)
    loop.ramp_contact("right_hand", 1.0)   # a contact's weight ramped 0 -> 1

The controller reads the simulator's exact state (`world.state()`), or, given an `observer`, what
the robot's sensors and state estimator give: an object with `sample()` (take the current physics
step's sample) and `observe() -> (q, v, t)` (the same, then the state), such as
escher_core.state.robot_view.RobotView.
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

from escher_core.control.controller import MomentumController
from escher_core.control.result import ControllerResult


class ClosedLoop:
    def __init__(self, world, controller: MomentumController, hold_target=None, observer=None):
        if tuple(world.joint_names) != tuple(controller.model.joint_names):
            raise ValueError("world and controller model disagree on the joint order")
        self.world, self.ctrl = world, controller
        self.hold_target = hold_target
        self.observer = observer
        self.fallbacks = 0
        self.max_violation = 0.0

    def hold(self, duration: float) -> None:
        """Joint hold (the world's stand-prep PD) for `duration` s."""
        for _ in range(int(round(duration / self.world.dt))):
            self.world.step(self.world.joint_hold_efforts(self.hold_target))
            if self.observer is not None:
                self.observer.sample()           # the estimator sees every sample

    def state(self) -> tuple[np.ndarray, np.ndarray, float]:
        """(q, v, t) as the controller gets them: the observer's, else the simulator's."""
        if self.observer is not None:
            return self.observer.observe()
        st = self.world.state()
        return st.q, st.v, st.time

    def handover(self) -> None:
        self.ctrl.activate(*self.state())

    def tick(self) -> ControllerResult:
        res = self.ctrl.step(*self.state())
        self.world.step(res.tau)
        self.fallbacks += int(res.fallback)
        if not res.fallback:
            self.max_violation = max(self.max_violation, res.max_violation)
        return res

    def run(self, duration: float, on_tick: Callable[[int, ControllerResult], None] | None = None,
            before_tick: Callable[[int], None] | None = None) -> ControllerResult:
        """Run `duration` s of control; callbacks get the tick index (and the result)."""
        res = None
        for k in range(int(round(duration / self.world.dt))):
            if before_tick is not None:
                before_tick(k)
            res = self.tick()
            if on_tick is not None:
                on_tick(k, res)
        return res

    def ramp_contact(self, contact: str, duration: float) -> None:
        """Load `contact` smoothly: its weight from 1/n to 1 over `duration` s of control (the motion
        manager's contact weight ramp, the force-limit ramp of a contact switching on)."""
        n = int(round(duration / self.world.dt))
        self.run(duration, before_tick=lambda k: self.ctrl.set_contact_weights({contact: (k + 1) / n}))

    def com(self) -> np.ndarray:
        return self.world.ground_truth().com

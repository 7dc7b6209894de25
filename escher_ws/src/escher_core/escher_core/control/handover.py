"""The handover between joint hold and the momentum controller (stand-prep, then balance), as the
momentum controller node runs it on every joint state.

Who commands the joints:
- before the first takeover the controller stays SILENT: the comms manager holds the joints (its
  joint PD to the nominal stance) and the controller sends nothing;
- CONTROL: the QP commands the joints;
- after a takeover, a requested joint hold is the controller's own joint PD (HOLD), so the robot
  is never left without a command.

Without a motion manager the controller takes over `settle_time` s of sim time after the first
joint state, and no earlier than `settle_wall_time` s of wall time after start (both parameters of
the controller's config, read at every joint state) (joint hold runs
faster than real time; the wall time lets a motion manager's latched contact set be discovered
first). Once a motion manager has spoken (a contact set or controller_active), it decides:
control while it asks for the controller and at least one contact is loaded, hold otherwise.
"""
from __future__ import annotations

import enum
import time
from collections.abc import Callable
from dataclasses import dataclass

from escher_core.control.result import ControllerResult


class Mode(enum.Enum):
    SILENT = "silent"     # the comms manager holds the joints; send nothing
    CONTROL = "control"   # the QP commands
    HOLD = "hold"         # the controller's joint PD (after a takeover)


@dataclass
class Command:
    """What to send for one joint state: `result` (None: nothing), and a transition to log."""

    mode: Mode
    result: ControllerResult | None
    event: str | None = None          # info: "taking over from joint hold", ...
    error: str | None = None          # error: the controller tick failed, joint PD sent instead


class Handover:
    """Decides, for each joint state, whether the controller commands, holds or stays silent."""

    def __init__(self, config, wall_clock: Callable[[], float] = time.monotonic):
        """config: a ControllerConfig (settle_time, settle_wall_time: s); wall_clock: s."""
        self.config = config
        self.wall_clock = wall_clock
        self.start_wall = wall_clock()
        self.first_stamp: float | None = None
        self.motion_manager_seen = False
        self.motion_manager_active = True
        self.took_over = False

    def on_joint_state(self, t: float) -> None:
        """A joint state at sim time t (s) arrived, usable or not: the settle time counts from the first."""
        if self.first_stamp is None:
            self.first_stamp = t

    def on_contact_set(self) -> None:
        """A motion manager's ContactSet arrived (the controller accepted it)."""
        self.motion_manager_seen = True

    def on_controller_active(self, active: bool) -> None:
        """The motion manager's controller_active: False asks for joint hold."""
        self.motion_manager_seen = True
        self.motion_manager_active = bool(active)

    def wants_control(self, t: float, any_contact: bool) -> bool:
        """Should the QP command at sim time t (s)? any_contact: a contact is loaded."""
        self.on_joint_state(t)
        if self.motion_manager_seen:
            return self.motion_manager_active and any_contact
        waited = (self.wall_clock() - self.start_wall) >= self.config.settle_wall_time
        return waited and t - self.first_stamp >= self.config.settle_time

    def will_control(self, ctrl, t: float) -> bool:
        """Will `command` at sim time t (s) run `ctrl` (a MomentumController) rather than hold?"""
        return self.wants_control(t, any(c.active for c in ctrl.contacts.values()))

    def command(self, ctrl, q, v, t: float) -> Command:
        """One joint state (q, v at sim time t) through `ctrl` (a MomentumController).

        A malformed state raises ValueError (send nothing for it); any other failure of the
        controller tick gives its joint PD, flagged as a fallback, and the error."""
        if not self.will_control(ctrl, t):
            event = None
            if ctrl.active:
                ctrl.deactivate()
                event = "joint hold requested: controller inactive"
            if not self.took_over:
                return Command(Mode.SILENT, None, event)
            return Command(Mode.HOLD, ctrl.hold_command(q, v), event)
        event = None
        try:
            if not ctrl.active:
                ctrl.activate(q, v, t)
                event = "taking over from joint hold"
            self.took_over = True
            return Command(Mode.CONTROL, ctrl.step(q, v, t), event)
        except ValueError:
            raise
        except Exception as err:  # noqa: BLE001 -- never leave the robot without a command
            res = ctrl.hold_command(q, v)
            res.fallback, res.message = True, f"controller tick failed ({err!r}): joint PD"
            return Command(Mode.HOLD, res, event, error=f"controller tick failed: {err!r}")

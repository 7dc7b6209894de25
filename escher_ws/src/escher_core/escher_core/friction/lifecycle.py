"""The life of one estimation request (thesis 5.4), from acceptance to its end, without ROS.

    idle --accept--> pending --start tick--> running --Algorithm 1 ends--> done | aborted
                        \\--------------- abort (code, reason) -----------------/
                        \\-- cancel --> cancelled <-- F_T,d ramped to 0 -- cancel (running)

`accept` checks a request: its values, the hand's contact (now, or at its start tick for a
scheduled start), that no other request is served, that a scheduled start is not in the past.
Pending waits for its start tick: the next sensor tick, or the first at or after `start_time`;
the contact is checked there. Running steps an EstimationRun each tick. A motion state without the
hand's contact aborts the run on its next tick (the hand's setpoint is then released); a sensor
intake failure or silence aborts at once. `cancel` (the user's) ends a pending request at once and
a running one after F_T,d has been ramped back to 0, as at a normal end (code CANCELLED). `release`
ends the service of the request (idle again).
The friction_estimator node keeps the threads, services and messages; the decisions are here.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum, IntEnum

from escher_core.friction.observer import ObserverConfig
from escher_core.friction.run import EstimationRequest, EstimationRun, RunOutput
from escher_core.friction.ticks import SensorTick
from escher_core.model.robot_model import RobotModel


class RunCode(IntEnum):
    """Why a request or a run ended as it did: the `code` constants of FrictionEstimate (and of
    EstimateFriction's response); a test compares the two."""

    OK = 0
    INVALID_REQUEST = 1
    NOT_IN_CONTACT = 2
    BUSY = 3
    START_TIME_PAST = 4
    CONTACT_LOST = 5
    NO_SLIP = 6
    NO_SENSOR_DATA = 7
    INTAKE_FAILED = 8
    CANCELLED = 9


class Phase(Enum):
    IDLE = "idle"
    PENDING = "pending"       # accepted, waiting for its start tick
    RUNNING = "running"
    DONE = "done"
    ABORTED = "aborted"
    CANCELLED = "cancelled"


@dataclass(frozen=True)
class ContactState:
    """What the motion manager says about the contacts (from its MotionState)."""

    behavior: str
    contacts: tuple[str, ...]
    message: str = ""

    def holds(self, hand: str) -> bool:
        """The hand is in contact in multi_contact."""
        return self.behavior == "multi_contact" and hand in self.contacts


@dataclass(frozen=True)
class Outcome:
    code: RunCode
    message: str

    @property
    def ok(self) -> bool:
        return self.code == RunCode.OK


@dataclass(frozen=True)
class TickOutcome:
    """What one sensor tick did to the run: its output, whether to send its setpoint, whether the
    run started on it, and whether it ended the run (aborted: release the hand's setpoint)."""

    output: RunOutput
    send_setpoint: bool
    started: bool
    ended: bool
    aborted: bool


class EstimationLifecycle:
    def __init__(self, model: RobotModel) -> None:
        self.model = model
        self.phase = Phase.IDLE
        self.request: EstimationRequest | None = None
        self.observer_config: ObserverConfig | None = None
        self.stored = None          # the surface a fast request confirms (escher_core.friction.surfaces)
        self.run: EstimationRun | None = None
        self.last_output: RunOutput | None = None
        self.contact: ContactState | None = None
        self.ticks = 0                  # sensor ticks the run has used
        self.abort_code = RunCode.OK    # a pending or final abort
        self.abort_reason = ""
        self.cancel_reason = ""         # a cancel asked for
        self.low_force_since: float | None = None   # s: the observed F_N below the contact-loss floor since

    # --- state ----------------------------------------------------------------------------
    @property
    def busy(self) -> bool:
        """A request is served: from acceptance until release()."""
        return self.phase != Phase.IDLE

    @property
    def active(self) -> bool:
        """Accepted and not ended (it may wait for its start tick)."""
        return self.phase in (Phase.PENDING, Phase.RUNNING)

    @property
    def started(self) -> bool:
        """The run has had its start tick."""
        return self.run is not None

    def contact_problem(self, hand: str) -> str:
        state = self.contact.behavior if self.contact else "unknown (no motion state yet)"
        return (f"{hand} is not in contact: estimation needs the motion manager in multi_contact with "
                f"{hand} in contact, it is in '{state}'")

    # --- inputs ---------------------------------------------------------------------------
    def accept(self, request: EstimationRequest, observer_config: ObserverConfig,
               newest_tick_time: float, stored=None) -> Outcome:
        """Accept `request` (pending) or refuse it, changing nothing. `newest_tick_time`: sim time
        (s) of the newest sensor tick seen (nan: none yet); `stored`: the surface memory's entry
        of the request's surface_id (the run then confirms it, EstimationRun)."""
        problem = request.validate()
        if problem:
            return Outcome(RunCode.INVALID_REQUEST, problem)
        # a run scheduled for a later tick (start_time) checks the contact when it starts
        if request.start_time == 0 and not (self.contact and self.contact.holds(request.hand)):
            return Outcome(RunCode.NOT_IN_CONTACT, self.contact_problem(request.hand))
        if self.busy:
            return Outcome(RunCode.BUSY, "an estimation is already running; wait for its result")
        if request.start_time > 0 and request.start_time < newest_tick_time - 1e-9:
            return Outcome(RunCode.START_TIME_PAST, (
                f"start_time {request.start_time:.3f} s is in the past (the newest sensor tick is at "
                f"{newest_tick_time:.3f} s): give 0 (the next tick) or a later sim time"))
        self.phase, self.request, self.observer_config = Phase.PENDING, request, observer_config
        self.stored = stored
        self.run, self.last_output, self.ticks = None, None, 0
        self.low_force_since: float | None = None
        self.abort_code, self.abort_reason, self.cancel_reason = RunCode.OK, "", ""
        return Outcome(RunCode.OK, "accepted")

    def on_contact_state(self, state: ContactState) -> None:
        """A new motion state; a running estimation whose hand left the contact aborts on its next tick."""
        self.contact = state
        if self.phase == Phase.RUNNING and not state.holds(self.request.hand):
            self._abort_later(RunCode.CONTACT_LOST,
                              f"contact lost: motion manager in '{state.behavior}' ({state.message})")

    def abort(self, code: RunCode, reason: str) -> bool:
        """End an accepted request now (sensor intake failure or silence); whether one was active."""
        self._abort_later(code, reason)
        if not self.active:
            return False
        self.phase = Phase.ABORTED
        return True

    def cancel(self, reason: str) -> bool:
        """Cancel the active request: a pending one ends now, a running one ramps F_T,d back to 0
        from its next tick on and then ends. Whether one was active (False: nothing to cancel)."""
        if not self.active:
            return False
        self.cancel_reason = self.cancel_reason or reason
        if self.phase == Phase.PENDING:
            self.phase = Phase.CANCELLED
        else:
            self.run.cancel()
        return True

    def _watch_normal_force(self, t: float, f_n: float) -> None:
        """CONTACT_LOST once the observed normal force (N) has stayed below contact_loss_fraction x
        F_N,d for contact_loss_time s of sim time: the surface moved or went from under the hand (the
        slip safeguard is suspended while the run slides the hand; issue 18)."""
        r = self.request
        floor = r.contact_loss_fraction * r.normal_force
        if not (f_n < floor) and math.isfinite(f_n):
            self.low_force_since = None
            return
        if self.low_force_since is None:
            self.low_force_since = t
        if t - self.low_force_since + 1e-12 >= r.contact_loss_time:
            self._abort_later(RunCode.CONTACT_LOST, (
                f"contact lost: the hand's normal force is {f_n:.2f} N, below {floor:.2f} N "
                f"({r.contact_loss_fraction:g} x F_N,d) for {t - self.low_force_since:.3f} s"))

    def _abort_later(self, code: RunCode, reason: str) -> None:
        if not self.abort_reason:       # the first reason is the one reported
            self.abort_code, self.abort_reason = code, reason

    def on_tick(self, tick: SensorTick) -> TickOutcome | None:
        """One complete sensor tick; None while the request waits or when none is active."""
        if self.phase == Phase.PENDING:
            if tick.t < self.request.start_time - 1e-10:
                return None                 # a requested start time not reached yet
            if not (self.contact and self.contact.holds(self.request.hand)):
                self.abort(RunCode.NOT_IN_CONTACT,
                           f"at the start tick (t = {tick.t:.3f} s): {self.contact_problem(self.request.hand)}")
                return None
            self.run = EstimationRun(self.model, self.request, tick.t, self.observer_config, self.stored)
            self.phase, started = Phase.RUNNING, True
        elif self.phase == Phase.RUNNING:
            started = False
        else:
            return None
        out = self.run.step(tick)
        self.last_output = out
        self.ticks += 1
        # from the calibration's end (the tare) and one averaging window after it (its mean)
        if tick.t - self.run.t0 >= self.request.calibration_time + self.request.average_window - 1e-9:
            self._watch_normal_force(tick.t, out.progress.f_n)
        if self.abort_reason:
            self.phase = Phase.ABORTED
            return TickOutcome(out, send_setpoint=False, started=started, ended=True, aborted=True)
        if out.done:
            slipped = bool(out.result and (out.result.slip_detected or getattr(out.result, "confirmed", False)))
            self.phase = Phase.CANCELLED if self.cancel_reason else Phase.DONE if slipped else Phase.ABORTED
            return TickOutcome(out, send_setpoint=True, started=started, ended=True, aborted=not slipped)
        return TickOutcome(out, send_setpoint=True, started=started, ended=False, aborted=False)

    def release(self) -> None:
        """The request has been answered: idle again (a new one may be accepted)."""
        self.phase = Phase.IDLE

    # --- the answer -----------------------------------------------------------------------
    def outcome(self) -> Outcome:
        """How the ended request went: OK (mu_s found) or the code and reason of its end."""
        result = self.last_output.result if self.last_output is not None else None
        if self.phase == Phase.CANCELLED:
            return Outcome(RunCode.CANCELLED, self.cancel_reason)
        if not self.abort_reason and result is not None and getattr(result, "confirmed", False):
            return Outcome(RunCode.OK, f"surface confirmed: it held {result.f_t_max:.3f} N at F_N "
                                       f"{result.f_n_at_max:.3f} N without slip; mu_s = {result.mu_s:.4f} +- "
                                       f"{result.mu_s_sigma:.4f} (stored)")
        if not self.abort_reason and result is not None and result.slip_detected and math.isfinite(result.mu_s):
            fast = (f" +- {result.mu_s_sigma:.4f}, mu_k = {result.mu_k:.4f} +- {result.mu_k_sigma:.4f}"
                    if hasattr(result, "mu_s_sigma") else "")
            return Outcome(RunCode.OK, f"mu_s = {result.mu_s:.4f}{fast} (F_T,max {result.f_t_max:.3f} N at F_N "
                                       f"{result.f_n_at_max:.3f} N)")
        if self.abort_reason:
            return Outcome(self.abort_code, self.abort_reason)
        return Outcome(RunCode.NO_SLIP, f"{'the fast method' if hasattr(result, 'mu_s_sigma') else 'Algorithm 1'} ended without slip ({result.reason})" if result else "no result")

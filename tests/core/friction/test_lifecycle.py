"""The life of an estimation request (escher_core.friction.lifecycle), without ROS: what is
refused at acceptance, the scheduled start and its contact check, an abort when the contact goes,
and the recorded run of the shipped sample carried to its end with the offline estimate."""
from __future__ import annotations

import math

import numpy as np
import pytest

from escher_core import paths, topics
from escher_core.bag import BagReader
from escher_core.friction.config import EstimatorConfig
from escher_core.friction.lifecycle import ContactState, EstimationLifecycle, Outcome, Phase, RunCode
from escher_core.friction.offline import estimate_from_bag, recorded_run
from escher_core.friction.ticks import SensorTick, TickAssembler
from escher_core.model import names
from escher_core.model.robot_model import RobotModel

MODEL = RobotModel()
CONFIG = EstimatorConfig.load()
IN_CONTACT = ContactState("multi_contact", ("right_hand",))
SAMPLE = paths.repo_root() / "bags" / "escher_k2_estimate.mcap"


def request(**fields):
    base = dict(hand="right_hand", normal_force=15.0, step=0.5)
    base.update(fields)
    return CONFIG.request(**base)


def still(t0: float, n: int):
    """n sensor ticks of a robot standing still (s of sim time from t0, 1 ms apart)."""
    q, v = MODEL.neutral_q(), np.zeros(MODEL.nv)
    for i in range(n):
        t = round(t0 + i * 0.001, 9)
        yield SensorTick(t=t, stamp_ns=int(round(t * 1e9)), q=q, v=v,
                         ft={f: (np.array([0.0, 0.0, 370.0]), np.zeros(3)) for f in names.FEET},
                         specific_force=np.array([0.0, 0.0, 9.81]), gyro=np.zeros(3),
                         imu_orientation=np.array([0.0, 0.0, 0.0, 1.0]))


def lifecycle(contact: ContactState | None = IN_CONTACT) -> EstimationLifecycle:
    life = EstimationLifecycle(MODEL)
    if contact is not None:
        life.on_contact_state(contact)
    return life


@pytest.mark.parametrize("contact,fields,code,says", [
    (IN_CONTACT, {"hand": "right"}, RunCode.INVALID_REQUEST, "accepted: left_hand, right_hand"),
    (IN_CONTACT, {"step": -1.0}, RunCode.INVALID_REQUEST, "step"),
    (None, {}, RunCode.NOT_IN_CONTACT, "no motion state yet"),
    (ContactState("stand_manipulate", ()), {}, RunCode.NOT_IN_CONTACT, "'stand_manipulate'"),
    (ContactState("multi_contact", ("left_hand",)), {}, RunCode.NOT_IN_CONTACT, "right_hand is not in contact"),
    (IN_CONTACT, {"start_time": 1.0}, RunCode.START_TIME_PAST, "in the past"),
    (IN_CONTACT, {"method": "bisect"}, RunCode.INVALID_REQUEST, "accepted: steps, fast"),
    (IN_CONTACT, {"method": "fast", "conservative_sigmas": -1.0}, RunCode.INVALID_REQUEST, "conservative_sigmas"),
    (IN_CONTACT, {"method": "fast", "ramp_rate": float("nan")}, RunCode.INVALID_REQUEST, "ramp_rate"),
])
def test_a_refused_request_says_why_and_changes_nothing(contact, fields, code, says):
    life = lifecycle(contact)
    outcome = life.accept(request(**fields), CONFIG.observer(), newest_tick_time=2.0)
    assert (outcome.code, life.phase, life.busy) == (code, Phase.IDLE, False)
    assert says in outcome.message


def test_one_request_at_a_time_until_released():
    life = lifecycle()
    assert life.accept(request(), CONFIG.observer(), math.nan).ok and life.phase == Phase.PENDING
    assert life.accept(request(), CONFIG.observer(), math.nan).code == RunCode.BUSY
    life.abort(RunCode.NO_SENSOR_DATA, "no sensor data")
    assert life.phase == Phase.ABORTED and life.busy          # answered yet? not until released
    assert life.accept(request(), CONFIG.observer(), math.nan).code == RunCode.BUSY
    life.release()
    assert life.accept(request(), CONFIG.observer(), math.nan).ok


def test_a_scheduled_start_waits_for_its_tick_and_checks_the_contact_there():
    life = lifecycle(contact=None)                       # no contact: a scheduled start is still accepted
    assert life.accept(request(start_time=0.05), CONFIG.observer(), newest_tick_time=0.0).ok
    ticks = list(still(0.0, 100))
    assert all(life.on_tick(t) is None for t in ticks[:50]) and life.phase == Phase.PENDING
    assert life.on_tick(ticks[50]) is None                # t = 0.05 s: not in contact there
    assert life.phase == Phase.ABORTED and not life.started
    outcome = life.outcome()
    assert outcome.code == RunCode.NOT_IN_CONTACT and "at the start tick (t = 0.050 s)" in outcome.message


def test_a_scheduled_start_in_contact_starts_on_that_tick():
    life = lifecycle()
    assert life.accept(request(start_time=0.02), CONFIG.observer(), newest_tick_time=0.0).ok
    steps = [life.on_tick(t) for t in still(0.0, 40)]
    assert steps[:20] == [None] * 20 and steps[20].started and not any(s.started for s in steps[21:])
    assert life.run.t0 == pytest.approx(0.02) and life.ticks == 20
    assert all(s.send_setpoint and not s.ended for s in steps[20:])
    assert steps[-1].output.progress.phase == "calibrating"   # F_T,d = 0 for the calibration second
    assert steps[-1].output.setpoint.tolist() == [0.0, 0.0, 15.0]


def test_losing_the_contact_aborts_on_the_next_tick_and_releases_the_hand():
    life = lifecycle()
    assert life.accept(request(), CONFIG.observer(), math.nan).ok
    ticks = still(0.0, 30)
    for _ in range(10):
        life.on_tick(next(ticks))
    life.on_contact_state(ContactState("stand_manipulate", (), "slip safeguard"))
    assert life.phase == Phase.RUNNING                    # the run ends on its next tick
    step = life.on_tick(next(ticks))
    assert step.ended and step.aborted and not step.send_setpoint
    assert life.on_tick(next(ticks)) is None and life.phase == Phase.ABORTED
    outcome = life.outcome()
    assert outcome.code == RunCode.CONTACT_LOST and "'stand_manipulate' (slip safeguard)" in outcome.message


def test_an_abort_when_nothing_runs_changes_nothing():
    life = lifecycle()
    assert life.abort(RunCode.INTAKE_FAILED, "intake") is False and life.phase == Phase.IDLE
    assert life.accept(request(), CONFIG.observer(), math.nan).ok   # a new request starts clean
    assert life.abort_code == RunCode.OK


def replaying(reader: BagReader):
    """(lifecycle, tick assembler, motion-state topic, request) for the sample's recorded run,
    accepted and scheduled on its recorded start tick."""
    recorded = recorded_run(reader.messages_present(tuple(topics.absolute(t) for t in
                                                            (topics.ESTIMATE_PROGRESS, topics.ESTIMATE_RESULT))))
    life, assembler = EstimationLifecycle(MODEL), TickAssembler(MODEL.joint_names)
    req = request(normal_force=recorded.request.normal_force, step=recorded.request.step,
                  step_period=recorded.request.step_period, hold_time=recorded.request.hold_time,
                  max_tangential_force=recorded.request.max_tangential_force,
                  direction=recorded.request.direction, start_time=recorded.start_time)
    assert life.accept(req, recorded.observer, math.nan).ok
    return life, assembler, topics.absolute(topics.MOTION_STATE), req


def test_the_recorded_run_goes_to_done_with_the_offline_estimate():
    """The sample's sensor ticks and motion states, in their recorded order, through the lifecycle
    as the node feeds it: scheduled on the recorded start tick, it ends done with the offline mu_s."""
    with BagReader(SAMPLE) as reader:
        offline = estimate_from_bag(reader.messages_present)
        life, assembler, state_topic, req = replaying(reader)
        ended = None
        for topic, _, msg in reader.messages([*assembler.topics, state_topic]):
            if topic == state_topic:
                life.on_contact_state(ContactState(msg.behavior, tuple(msg.contacts), msg.message))
                continue
            for tick in assembler.add(topic, msg):
                step = life.on_tick(tick)
                ended = step if step is not None and step.ended else ended
            if ended:
                break
    assert ended is not None and not ended.aborted and life.phase == Phase.DONE
    assert life.outcome().code == RunCode.OK
    assert life.last_output.result.mu_s == offline["mu_s"]      # the same ticks, the same code
    assert life.last_output.progress.phase == "done" and life.last_output.setpoint[1] == 0.0


def test_a_pending_request_cancelled_ends_at_once_and_nothing_to_cancel_says_so():
    life = lifecycle()
    assert life.cancel("user") is False and life.phase == Phase.IDLE
    assert life.accept(request(start_time=0.5), CONFIG.observer(), newest_tick_time=0.0).ok
    assert life.cancel("user") and life.phase == Phase.CANCELLED and not life.active
    assert all(life.on_tick(t) is None for t in still(0.0, 10))
    assert life.outcome() == Outcome(RunCode.CANCELLED, "user")


def test_a_cancelled_run_ramps_the_tangential_setpoint_back_to_zero_then_ends_cancelled():
    """The sample's recorded run, cancelled 2 s into Algorithm 1 (F_T,d 2-4 N): F_T,d falls
    monotonically to 0 over ramp_down_time, F_N,d stays, and the outcome is CANCELLED."""
    with BagReader(SAMPLE) as reader:
        life, assembler, state_topic, req = replaying(reader)
        steps, cancel_at = [], req.start_time + req.calibration_time + 2.0
        for topic, _, msg in reader.messages([*assembler.topics, state_topic]):
            if topic == state_topic:
                life.on_contact_state(ContactState(msg.behavior, tuple(msg.contacts), msg.message))
                continue
            for tick in assembler.add(topic, msg):
                if life.phase == Phase.RUNNING and tick.t >= cancel_at and not life.cancel_reason:
                    assert life.cancel("user") and life.phase == Phase.RUNNING
                step = life.on_tick(tick)
                if step is not None:
                    steps.append((tick.t, step))
            if steps and steps[-1][1].ended:
                break
    after = [(t, s) for t, s in steps if t >= cancel_at]
    f_t = [s.output.setpoint[1] for _, s in after]
    assert f_t[0] > 1.0 and f_t[-1] == 0.0 and all(b <= a + 1e-12 for a, b in zip(f_t, f_t[1:]))
    assert all(s.output.setpoint[2] == req.normal_force for _, s in after)
    assert after[-1][0] - after[0][0] == pytest.approx(req.ramp_down_time, abs=0.002)
    assert after[-1][1].ended and life.phase == Phase.CANCELLED
    assert life.outcome() == Outcome(RunCode.CANCELLED, "user")
    assert life.last_output.result.reason == "cancelled" and life.last_output.progress.phase == "done"


def test_fast_request_calibrates_then_ramps_at_its_rate():
    """The fast method's run: F_T,d = 0 over the (shorter) calibration, then the ramp at ramp_rate
    from its end; a robot that never slips (no hand force seen) reaches max_tangential_force
    and ends without slip (NO_SLIP), reported by the fast method."""
    life = lifecycle()
    req = request(method="fast", ramp_rate=10.0, max_tangential_force=5.0)
    assert req.calibration_time == CONFIG.fast_calibration_time and req.method == "fast"
    assert life.accept(req, CONFIG.observer(), newest_tick_time=0.0).ok
    setpoints, end = [], None
    for tick in still(1.0, 4000):       # the ramp to 5 N, then ramp_down_time back to 0
        step = life.on_tick(tick)
        setpoints.append((tick.t, step.output.setpoint[1], step.output.progress.phase))
        if step.ended:
            end = step
            break
    t_ramp = 1.0 + CONFIG.fast_calibration_time
    assert all(f == 0.0 and phase == "calibrating" for t, f, phase in setpoints if t < t_ramp - 1e-9)
    at = {round(t, 3): f for t, f, _ in setpoints}
    assert at[round(t_ramp + 0.3, 3)] == pytest.approx(3.0, abs=0.011)
    assert end is not None and end.aborted
    outcome = life.outcome()
    assert outcome.code == RunCode.NO_SLIP and "fast method" in outcome.message
    assert life.last_output.result.reason == "max_tangential_force"


def test_a_known_surface_is_confirmed_within_a_second():
    """A fast request with a stored surface (escher_core.friction.surfaces) ramps at
    confirm_ramp_rate to ((1 - confirm_margin) mu_s - confirm_sigmas sigma) F_N,d, holds it; the palm never moves
    (a robot standing still), so the surface is confirmed: the result is the stored value, OK,
    within 1 s of robot time (calibration included)."""
    from escher_core.friction.surfaces import Surface
    stored = Surface("table", 0.45, 0.004, 0.33, 0.01, 1, 0, 0.0)
    life = lifecycle()
    req = request(method="fast", surface_id="table")
    assert life.accept(req, CONFIG.observer(), newest_tick_time=0.0, stored=stored).ok
    phases, highest = set(), 0.0
    for tick in still(1.0, 3000):
        step = life.on_tick(tick)
        phases.add(step.output.progress.phase)
        highest = max(highest, step.output.setpoint[1])
        if step.ended:
            break
    result = life.last_output.result
    assert life.outcome().ok and "confirmed" in life.outcome().message
    assert result.confirmed and result.mu_s == 0.45 and result.mu_s_sigma == 0.004 and result.mu_k == 0.33
    assert result.duration <= 1.0
    assert highest == pytest.approx(((1 - CONFIG.confirm_margin) * 0.45 - CONFIG.confirm_sigmas * 0.004) * 15.0, abs=0.05)
    assert {"calibrating", "confirming", "ramp_down", "done"} <= phases


def test_conservative_cone_and_uncertainty_of_a_result():
    """The controller gets mu_s - n sigma (never below 0); Algorithm 1's result has no sigma."""
    from escher_core.estimation.fast import FastResult
    from escher_core.friction.run import conservative_mu, uncertainty
    fast = FastResult(mu_s=0.47, f_t_max=7.05, f_n_at_max=15.0, t_max=1.0, duration=1.8, slip_detected=True,
                      reason="slip", measurements=(), mu_s_sigma=0.004, mu_k=0.35, mu_k_sigma=0.01)
    assert conservative_mu(fast, 2.0) == pytest.approx(0.462) and conservative_mu(fast, 0.0) == 0.47
    assert conservative_mu(fast, 1000.0) == 0.0
    assert uncertainty(fast) == (0.004, 0.35, 0.01)
    from escher_core.estimation.algorithm1 import FrictionResult
    steps = FrictionResult(0.4667, 7.0, 15.0, 14.0, 18.5, True, "slip", ())
    assert conservative_mu(steps, 2.0) == 0.4667 and all(math.isnan(x) for x in uncertainty(steps))


def loaded(t0: float, n: int, less: float):
    """still() with the feet carrying `less` N more along the right palm's normal (world; the
    ankle F/T frames are the world's at the neutral posture): the hand carries that much less."""
    MODEL.update_kinematics(MODEL.neutral_q(), np.zeros(MODEL.nv))
    normal = MODEL.frame_placement(names.CONTACT_FRAMES["right_hand"])[1][:, 2]
    for tick in still(t0, n):
        tick.ft.update({f: (np.array([0.0, 0.0, 370.0]) + 0.5 * less * normal, np.zeros(3)) for f in names.FEET})
        yield tick


def test_the_hand_force_falling_under_the_contact_loss_floor_aborts_with_contact_lost():
    life = lifecycle()
    assert life.accept(request(), CONFIG.observer(), math.nan).ok
    for tick in still(1.0, 1300):                 # calibration (1 s, tared to F_N,d), one averaging window
        life.on_tick(tick)
    assert life.phase == Phase.RUNNING
    ended = None
    for tick in loaded(2.3, 400, 15.0):           # the feet take the hand's 15 N: the box has gone
        out = life.on_tick(tick)
        if out is not None and out.ended:
            ended = tick.t
            break
    assert ended is not None and life.phase == Phase.ABORTED
    assert life.outcome().code == RunCode.CONTACT_LOST and "normal force" in life.outcome().message
    # the 0.25 s mean crosses half of F_N,d after about half its window, then contact_loss_time
    assert 0.1 < ended - 2.3 < 0.25 + CONFIG.contact_loss_time


def test_a_hand_force_above_the_floor_keeps_the_run_going():
    life = lifecycle()
    assert life.accept(request(), CONFIG.observer(), math.nan).ok
    for tick in still(1.0, 1300):
        life.on_tick(tick)
    for tick in loaded(2.3, 400, 6.0):            # 6 N less on the hand: 9 N > 7.5 N
        out = life.on_tick(tick)
        assert out is None or not out.ended
    assert life.phase == Phase.RUNNING

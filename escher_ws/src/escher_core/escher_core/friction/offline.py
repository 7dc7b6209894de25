"""Offline re-estimation of a recorded run: the live pipeline over a bag's sensor messages.

The request, the start tick and the observer settings (the CoG-acceleration fusion) come from the
recorded friction_estimator progress (or result) messages; the same TickAssembler, eq. 5.3
observer and Algorithm 1 then run over the recorded sensor ticks from that start tick on, so the
offline estimate equals the live one. A bag stores resolved (absolute) topic names.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Iterable

from escher_core import topics
from escher_core.friction.cog_acceleration import THESIS_IMU_WEIGHT
from escher_core.friction.config import EstimatorConfig
from escher_core.friction.observer import ORIENTATIONS, ObserverConfig
from escher_core.friction.run import EstimationRequest, EstimationRun, result_summary
from escher_core.friction.surfaces import Surface
from escher_core.friction.ticks import TickAssembler
from escher_core.model.robot_model import RobotModel

PROGRESS, RESULT = topics.absolute(topics.ESTIMATE_PROGRESS), topics.absolute(topics.ESTIMATE_RESULT)
ESTIMATE_TOPICS = (PROGRESS, RESULT)

Messages = Iterable[tuple[str, int, object]]   # (topic, log time ns, message)


class OfflineError(ValueError):
    """The bag does not hold what an offline estimate needs (says what is missing)."""


@dataclass(frozen=True)
class RecordedRun:
    """What a bag says about one of its estimation runs."""

    request: EstimationRequest
    start_time: float            # s, sim time of the run's first sensor tick
    observer: ObserverConfig     # the live run's observer settings
    live: object | None          # the recorded /friction_estimator/result message, if any
    stored: Surface | None = None   # the remembered surface a confirmation run confirmed


def recorded_observer(first, config: EstimatorConfig) -> ObserverConfig:
    """The live run's observer settings from its first message. Bags recorded before the message
    had imu_weight_setting come from estimators that used the thesis's equal fusion; before it had
    orientation_source, force_tare and imu_crossover_hz, from ones that used the IMU's own
    orientation, no tare and the fusion alone (those fields' zero)."""
    source = {code: name for name, code in ORIENTATIONS.items()}
    code = int(getattr(first, "orientation_source", 0))
    if code not in source:
        raise OfflineError(f"the recorded orientation_source {code} is not one this estimator knows "
                           f"({', '.join(f'{c} = {n}' for c, n in source.items())})")
    return config.observer(getattr(first, "imu_weight_setting", THESIS_IMU_WEIGHT), source[code],
                           bool(getattr(first, "force_tare", False)), float(getattr(first, "imu_crossover_hz", 0.0)))


def recorded_stored(first) -> Surface | None:
    """The remembered surface a recorded run confirmed (its first message's stored_* fields), or
    None: a full estimate (stored_mu_s nan), or a bag recorded before the fields (0)."""
    mu_s = float(getattr(first, "stored_mu_s", 0.0))
    if not (math.isfinite(mu_s) and mu_s > 0):
        return None
    return Surface(first.surface_id, mu_s, float(first.stored_mu_s_sigma), float(first.stored_mu_k),
                   float(first.stored_mu_k_sigma), estimates=0, confirmations=0, updated=float(first.start_time))


def recorded_run(messages: Messages, config: EstimatorConfig | None = None, run: int = 1) -> RecordedRun:
    """The `run`-th (1 = the first) recorded run in the estimator's progress and result messages
    (a run is the messages of one start_time); what the recording does not say (timeout, filter
    settings) is the estimator's defaults (`config`)."""
    config = config or EstimatorConfig.load()
    if isinstance(run, bool) or not isinstance(run, int) or run < 1:
        raise OfflineError(f"run {run!r} is not accepted: the recorded run's number, 1 for the first")
    runs: dict[float, list] = {}          # start_time -> [first message, result, confirming]
    for topic, _, msg in messages:
        if topic not in ESTIMATE_TOPICS:
            continue
        entry = runs.setdefault(float(msg.start_time), [msg, None, False])
        entry[2] = entry[2] or msg.phase == "confirming"
        if topic == RESULT:
            entry[1] = msg
    if not runs:
        raise OfflineError(f"the bag has no {PROGRESS} or {RESULT} message: record an estimation run "
                           "(escher launch --record PATH, then escher estimate)")
    if run > len(runs):
        raise OfflineError(f"the bag holds {len(runs)} estimation run(s), not a run {run} (accepted: 1 to {len(runs)})")
    first, result, confirming = list(runs.values())[run - 1]
    stored = recorded_stored(first)
    if confirming and stored is None:
        raise OfflineError("the recorded run confirmed a remembered surface (surface memory) and was recorded "
                           "before the bag kept the stored value (FrictionEstimate.stored_mu_s): it is not "
                           "re-estimated offline")
    method = getattr(first, "method", "") or "steps"     # bags before the fast method: steps
    fast = {"ramp_rate": float(first.ramp_rate), "conservative_sigmas": float(first.conservative_sigmas),
            "surface_id": first.surface_id, "calibration_time": float(first.calibration_time),
            "fast_force_cutoff_hz": float(first.fast_force_cutoff_hz)} if method == "fast" else {}
    if stored is not None:
        fast.update(confirm_sigmas=float(first.confirm_sigmas), confirm_margin=float(first.confirm_margin),
                    confirm_ramp_rate=float(first.confirm_ramp_rate),
                    confirm_calibration_time=float(first.confirm_calibration_time),
                    confirm_hold_time=float(first.confirm_hold_time))
    request = EstimationRequest(hand=first.hand, normal_force=first.f_n_desired, step=first.step,
                                step_period=first.step_period, hold_time=first.hold_time,
                                max_tangential_force=first.max_tangential_force, direction=first.direction,
                                timeout=config.timeout, ramp_down_time=config.ramp_down_time,
                                fine_step=getattr(first, "fine_step", 0.0), method=method, **fast)
    return RecordedRun(request, float(first.start_time), recorded_observer(first, config), result, stored)


def rerun(open_messages: Callable[[tuple[str, ...]], Messages], model: RobotModel | None = None,
          observer: ObserverConfig | None = None, run: int = 1) -> tuple[EstimationRun, RecordedRun]:
    """Re-run the bag's `run`-th recorded estimation (1: the first) until it ends; a confirmation
    of a remembered surface confirms the recorded stored value. `open_messages(topics)` yields
    (topic, t_ns, msg) in log order. `observer` replaces the recorded observer settings (None:
    the recorded ones, so the result equals the live one)."""
    recorded = recorded_run(open_messages(ESTIMATE_TOPICS), run=run)
    t0 = recorded.start_time
    model = model or RobotModel()
    assembler = TickAssembler(model.joint_names)
    estimation = EstimationRun(model, recorded.request, t0, observer or recorded.observer, recorded.stored)
    for topic, _, msg in open_messages(assembler.topics):
        for tick in assembler.add(topic, msg):
            if tick.t < t0 - 1e-10:
                continue
            estimation.step(tick)
            if estimation.final:
                return estimation, recorded
    raise OfflineError(f"the bag ends before the recorded run (started at t = {t0:.3f} s) finished: "
                       "truncated recording")


def estimate_from_bag(open_messages: Callable[[tuple[str, ...]], Messages], model: RobotModel | None = None,
                      run: int = 1) -> dict:
    """Re-run the `run`-th recorded estimation (`rerun`). Returns the result summary (the keys of
    the live result) plus `live_mu_s` when recorded, and `run`."""
    estimation, recorded = rerun(open_messages, model, run=run)
    request, live = recorded.request, recorded.live
    summary = result_summary(estimation.result, recorded.start_time)
    summary.update(hand=request.hand, normal_force=request.normal_force, step=request.step,
                   start_time=recorded.start_time, live_mu_s=float(live.mu_s) if live is not None else math.nan,
                   method=request.method, run=run)
    if request.method == "fast":
        summary.update(ramp_rate=request.ramp_rate,
                       live_mu_s_sigma=float(live.mu_s_sigma) if live is not None else math.nan,
                       live_mu_k_estimate=float(live.mu_k_estimate) if live is not None else math.nan)
    return summary

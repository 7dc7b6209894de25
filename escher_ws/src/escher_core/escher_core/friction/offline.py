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
from escher_core.friction.ticks import TickAssembler
from escher_core.model.robot_model import RobotModel

PROGRESS, RESULT = topics.absolute(topics.ESTIMATE_PROGRESS), topics.absolute(topics.ESTIMATE_RESULT)
ESTIMATE_TOPICS = (PROGRESS, RESULT)

Messages = Iterable[tuple[str, int, object]]   # (topic, log time ns, message)


class OfflineError(ValueError):
    """The bag does not hold what an offline estimate needs (says what is missing)."""


@dataclass(frozen=True)
class RecordedRun:
    """What a bag says about its first estimation run."""

    request: EstimationRequest
    start_time: float            # s, sim time of the run's first sensor tick
    observer: ObserverConfig     # the live run's observer settings
    live: object | None          # the recorded /friction_estimator/result message, if any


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


def recorded_run(messages: Messages, config: EstimatorConfig | None = None) -> RecordedRun:
    """The first recorded run in the estimator's progress and result messages; what the recording
    does not say (timeout, filter settings) is the estimator's defaults (`config`)."""
    config = config or EstimatorConfig.load()
    first, result, confirming = None, None, False
    for topic, _, msg in messages:
        if topic not in ESTIMATE_TOPICS:
            continue
        if first is None:
            first = msg
        confirming = confirming or (msg.phase == "confirming" and math.isclose(msg.start_time, first.start_time))
        if topic == RESULT and math.isclose(msg.start_time, first.start_time):
            result = msg
    if first is None:
        raise OfflineError(f"the bag has no {PROGRESS} or {RESULT} message: record an estimation run "
                           "(escher launch --record PATH, then escher estimate)")
    if confirming:
        raise OfflineError("the recorded run confirmed a remembered surface (surface memory): its stored "
                           "value is not in the bag, so it is not re-estimated offline")
    method = getattr(first, "method", "") or "steps"     # bags before the fast method: steps
    fast = {"ramp_rate": float(first.ramp_rate), "conservative_sigmas": float(first.conservative_sigmas),
            "surface_id": first.surface_id, "calibration_time": float(first.calibration_time),
            "fast_force_cutoff_hz": float(first.fast_force_cutoff_hz)} if method == "fast" else {}
    request = EstimationRequest(hand=first.hand, normal_force=first.f_n_desired, step=first.step,
                                step_period=first.step_period, hold_time=first.hold_time,
                                max_tangential_force=first.max_tangential_force, direction=first.direction,
                                timeout=config.timeout, ramp_down_time=config.ramp_down_time,
                                fine_step=getattr(first, "fine_step", 0.0), method=method, **fast)
    return RecordedRun(request, float(first.start_time), recorded_observer(first, config), result)


def rerun(open_messages: Callable[[tuple[str, ...]], Messages], model: RobotModel | None = None,
          observer: ObserverConfig | None = None) -> tuple[EstimationRun, RecordedRun]:
    """Re-run the bag's first recorded estimation until Algorithm 1 ends; `open_messages(topics)`
    yields (topic, t_ns, msg) in log order. `observer` replaces the recorded observer settings
    (None: the recorded ones, so the result equals the live one)."""
    recorded = recorded_run(open_messages(ESTIMATE_TOPICS))
    t0 = recorded.start_time
    model = model or RobotModel()
    assembler = TickAssembler(model.joint_names)
    run = EstimationRun(model, recorded.request, t0, observer or recorded.observer)
    for topic, _, msg in open_messages(assembler.topics):
        for tick in assembler.add(topic, msg):
            if tick.t < t0 - 1e-10:
                continue
            run.step(tick)
            if run.result is not None:
                return run, recorded
    raise OfflineError(f"the bag ends before the recorded run (started at t = {t0:.3f} s) finished: "
                       "truncated recording")


def estimate_from_bag(open_messages: Callable[[tuple[str, ...]], Messages], model: RobotModel | None = None) -> dict:
    """Re-run the recorded estimation (`rerun`). Returns the result summary (the keys of the live
    result) plus `live_mu_s` when recorded."""
    run, recorded = rerun(open_messages, model)
    request, live = recorded.request, recorded.live
    summary = result_summary(run.result, recorded.start_time)
    summary.update(hand=request.hand, normal_force=request.normal_force, step=request.step,
                   start_time=recorded.start_time, live_mu_s=float(live.mu_s) if live is not None else math.nan,
                   method=request.method)
    if request.method == "fast":
        summary.update(ramp_rate=request.ramp_rate,
                       live_mu_s_sigma=float(live.mu_s_sigma) if live is not None else math.nan,
                       live_mu_k_estimate=float(live.mu_k_estimate) if live is not None else math.nan)
    return summary

"""Offline re-estimation of a recorded run: the live pipeline over a bag's sensor messages.

The request and the start tick come from the recorded /friction_estimator/progress (or result)
messages; the same TickAssembler, eq. 5.3 observer and Algorithm 1 then run over the recorded
sensor ticks from that start tick on, so the offline estimate equals the live one.
"""
from __future__ import annotations

import math
from typing import Callable, Iterable

from escher_core.friction.run import EstimationRequest, EstimationRun, result_summary
from escher_core.friction.ticks import SENSOR_TOPICS, TickAssembler
from escher_core.model.robot_model import RobotModel

ESTIMATE_TOPICS = ("/friction_estimator/progress", "/friction_estimator/result")

Messages = Iterable[tuple[str, int, object]]   # (topic, log time ns, message)


class OfflineError(ValueError):
    """The bag does not hold what an offline estimate needs (says what is missing)."""


def recorded_request(messages: Messages) -> tuple[EstimationRequest, float, object | None]:
    """(request, start time s, the recorded live result message or None) of the first recorded run."""
    first, result = None, None
    for topic, _, msg in messages:
        if topic not in ESTIMATE_TOPICS:
            continue
        if first is None:
            first = msg
        if topic == ESTIMATE_TOPICS[1] and math.isclose(msg.start_time, first.start_time):
            result = msg
    if first is None:
        raise OfflineError("the bag has no /friction_estimator/progress or /friction_estimator/result message: "
                           "record an estimation run (escher launch --record PATH, then escher estimate)")
    request = EstimationRequest(hand=first.hand, normal_force=first.f_n_desired, step=first.step,
                                step_period=first.step_period, hold_time=first.hold_time,
                                max_tangential_force=first.max_tangential_force, direction=first.direction)
    return request, float(first.start_time), result


def estimate_from_bag(open_messages: Callable[[tuple[str, ...]], Messages], model: RobotModel | None = None) -> dict:
    """Re-run the recorded estimation. `open_messages(topics)` yields (topic, t_ns, msg) in log order.

    Returns the result summary (the keys of the live result) plus `live_mu_s` when recorded.
    """
    request, t0, live = recorded_request(open_messages(ESTIMATE_TOPICS))
    model = model or RobotModel()
    assembler = TickAssembler(model.joint_names)
    run = EstimationRun(model, request, t0)
    for topic, _, msg in open_messages(tuple(SENSOR_TOPICS)):
        for tick in assembler.add(topic, msg):
            if tick.t < t0 - 1e-10:
                continue
            out = run.step(tick)
            if run.result is not None:
                summary = result_summary(run.result, t0)
                summary.update(hand=request.hand, normal_force=request.normal_force, step=request.step,
                               start_time=t0, live_mu_s=float(live.mu_s) if live is not None else math.nan)
                del out
                return summary
    raise OfflineError(f"the bag ends before the recorded run (started at t = {t0:.3f} s) finished: "
                       "truncated recording")

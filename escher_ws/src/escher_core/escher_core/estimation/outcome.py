"""What every estimation method answers once it ends (the tick interface's tail, shared by
Algorithm 1 and the fast method): `done`, `result`, `measurements`, `stop(t, reason)`."""
from __future__ import annotations

import math


def number(name: str, value, *, positive: bool = False, nonneg: bool = False,
           optional: bool = False) -> float | None:
    """float(value), finite (and > 0 / >= 0 as asked; None passes when optional), else a
    ValueError naming `name` and what is accepted."""
    if value is None and optional:
        return None
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if positive and x <= 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    if nonneg and x < 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return x


class EstimationOutcome:
    """Mixin: the subclass sets `_result` (None while running), `_measurements` (a list) and
    implements `_finish(t, reason)`; NAME says who has not finished."""

    NAME = "the estimation"

    @property
    def done(self) -> bool:
        return self._result is not None

    @property
    def result(self):
        if self._result is None:
            raise RuntimeError(f"{self.NAME} has not finished; call update() until done")
        return self._result

    @property
    def measurements(self) -> tuple:
        return tuple(self._measurements)

    def stop(self, t: float, reason: str):
        """End the run now for a reason of the caller's (a safety stop, a cancel): t (s)."""
        t = number("t", t)
        if not reason or not isinstance(reason, str):
            raise ValueError(f"reason must be a non-empty string, got {reason!r}")
        if self._result is None:
            self._finish(t, reason)
        return self._result

"""Friction estimation: thesis Algorithm 1 (incremental friction approximation, eq. 5.4), the
thesis mode "steps", and the fast method "fast" (a ramp and the break in the per-tick signal)."""
from escher_core.estimation.algorithm1 import FrictionApproximation, FrictionResult, Measurement
from escher_core.estimation.fast import FastEstimation, FastResult

METHODS = ("steps", "fast")      # the accepted `method` values; "steps" (Algorithm 1) is the default


def check_method(method: str) -> str:
    """`method` if it is one of METHODS, else a ValueError listing them."""
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r} (accepted: {', '.join(METHODS)})")
    return method


__all__ = ["FastEstimation", "FastResult", "FrictionApproximation", "FrictionResult", "METHODS",
           "Measurement", "check_method"]

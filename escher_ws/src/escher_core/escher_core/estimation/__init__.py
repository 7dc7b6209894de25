"""Friction estimation: thesis Algorithm 1 (incremental friction approximation, eq. 5.4)."""
from escher_core.estimation.algorithm1 import FrictionApproximation, FrictionResult, Measurement

__all__ = ["FrictionApproximation", "FrictionResult", "Measurement"]

"""Gravity in the world frame (z up), written once for the simulator's IMU, the eq. 5.3 hand-force
observer and the floating-base estimator."""
from __future__ import annotations

import numpy as np

GRAVITY = np.array([0.0, 0.0, -9.81])   # m/s^2, world
G = 9.81                                 # m/s^2, its magnitude

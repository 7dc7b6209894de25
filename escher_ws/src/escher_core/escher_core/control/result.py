"""What one controller tick returns (the node publishes it as ControllerStatus)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import nnls


@dataclass
class ControllerResult:
    tau: np.ndarray                      # (38,) N m, model.joint_names order
    active: bool
    fallback: bool
    qp_status: str
    message: str
    solve_time: float                    # s: model update + QP build + solve
    max_violation: float                 # of the solution in the QP's own constraints
    iterations: int = 0
    qdd: np.ndarray | None = None        # (nv,)
    contacts: list[str] = field(default_factory=list)
    wrenches: dict = field(default_factory=dict)     # contact -> (6,) [f; m about the frame origin], contact frame
    world_forces: dict = field(default_factory=dict)  # contact -> (3,) N, world
    friction: dict = field(default_factory=dict)     # contact -> mu
    wrench_maps: dict = field(default_factory=dict)  # contact -> G (6, 16): wrench = G rho (eq. 3.8)
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))
    vcom: np.ndarray = field(default_factory=lambda: np.zeros(3))
    dcm: np.ndarray = field(default_factory=lambda: np.zeros(3))
    dcm_ref: np.ndarray = field(default_factory=lambda: np.zeros(3))
    vrp: np.ndarray = field(default_factory=lambda: np.zeros(3))         # commanded (with the DCM feedback)
    com_ref: np.ndarray = field(default_factory=lambda: np.zeros(3))
    vrp_ref: np.ndarray = field(default_factory=lambda: np.zeros(3))     # of the reference alone (eq. 3.5)

    @property
    def rho(self) -> dict[str, np.ndarray]:
        """contact -> (16,) pyramid coefficients giving its wrench (eq. 3.8): rho >= 0 with
        G rho = w up to the returned residual's size (the QP solved for w inside the cone of the
        rho >= 0; this recovers one rho of it by non-negative least squares, on request only)."""
        return {c: nnls(G, self.wrenches[c])[0] for c, G in self.wrench_maps.items()}

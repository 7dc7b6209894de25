"""Contact modelling shared by controller, estimator and support-region code."""
from escher_core.contact.pyramid import (
    N_BASIS,
    PYRAMIDS,
    contact_wrench_matrix,
    point_forces,
    pyramid_basis,
    rho_to_wrench,
    world_basis,
)

__all__ = [
    "N_BASIS",
    "PYRAMIDS",
    "contact_wrench_matrix",
    "point_forces",
    "pyramid_basis",
    "rho_to_wrench",
    "world_basis",
]

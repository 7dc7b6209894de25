"""The static-equilibrium CoM region of a multi-contact stance (thesis 5.1, 5.5).

`support_region(contacts, mass, pyramid)` is the exact region (iterative projection, one HiGHS LP
per direction, to a stated area tolerance); `thesis_region` is the thesis's own construction
(eq. 5.8, 5.9) to set beside it; `load_contacts` reads a contacts file.
"""
from escher_core.support.contacts import SupportContact
from escher_core.support.projection import SupportRegion, support_region

__all__ = ["SupportContact", "SupportRegion", "support_region"]

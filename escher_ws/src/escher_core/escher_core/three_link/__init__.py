"""The three-link planar arm of thesis Section 5.3: Algorithm 1 on a wall, from the base F/T sensor."""
from escher_core.three_link.scenario import (TABLE_5_1, ThreeLinkRun, run_table, run_three_link)

__all__ = ["TABLE_5_1", "ThreeLinkRun", "run_table", "run_three_link"]

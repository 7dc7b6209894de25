"""Messages of one sim tick, grouped by their header stamp: what a node that reads several topics
of the same instant needs (the friction estimator's sensor tick, the state estimator's sensor
sample, the controller's and the motion manager's joint state + base estimate).

    groups = StampGroups(("joints", "odom"), horizon_ns=5_000_000)
    for stamp_ns, parts in groups.add("joints", stamp_ns, msg):   # complete groups, oldest first
        tick(parts["joints"], parts["odom"])

A group is complete when every role has an item with its stamp. Items of different roles may
arrive in any order (separate DDS writers, an intake working off a backlog): complete groups wait
for older incomplete ones, which are given up (counted in `dropped`) only once an item more than
`horizon_ns` newer has arrived. An item at or before the newest group handed out (or given up) is
ignored: time only moves forward, unless it went back by more than RESTART_NS (a sim reset, a
replay started over): then the groups start afresh from it.
"""
from __future__ import annotations

from collections.abc import Iterable

RESTART_NS = 1_000_000_000   # ns: an item this much older than the last group handed out restarts the groups


class StampGroups:
    def __init__(self, roles: Iterable[str], horizon_ns: int = 0):
        self.roles = frozenset(roles)
        if not self.roles:
            raise ValueError("StampGroups needs at least one role")
        if horizon_ns < 0:
            raise ValueError(f"horizon_ns must be >= 0, got {horizon_ns}")
        self.horizon_ns = int(horizon_ns)
        self.partial: dict[int, dict[str, object]] = {}
        self.dropped = 0
        self.last_stamp = -1

    def add(self, role: str, stamp_ns: int, item) -> list[tuple[int, dict[str, object]]]:
        """The groups `item` (of `role`, stamped `stamp_ns` ns) completes or releases, oldest first,
        as (stamp ns, {role: item}); ValueError for an unknown role."""
        if role not in self.roles:
            raise ValueError(f"unknown role {role!r}; accepted: {', '.join(sorted(self.roles))}")
        if stamp_ns <= self.last_stamp - RESTART_NS:
            self.partial, self.last_stamp = {}, -1
        if stamp_ns <= self.last_stamp:
            return []
        self.partial.setdefault(int(stamp_ns), {})[role] = item
        done = []
        newest = max(self.partial)
        while self.partial:
            oldest = min(self.partial)
            parts = self.partial[oldest]
            if len(parts) == len(self.roles):
                done.append((oldest, parts))
            elif newest - oldest > self.horizon_ns:
                self.dropped += 1
            else:
                break
            del self.partial[oldest]
            self.last_stamp = oldest
        return done

    def skip_through(self, stamp_ns: int) -> None:
        """Ignore every item stamped at or before `stamp_ns`: the next group is the first one
        entirely after it."""
        for s in [s for s in self.partial if s <= stamp_ns]:
            del self.partial[s]
        self.last_stamp = max(self.last_stamp, int(stamp_ns))

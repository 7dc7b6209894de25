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

Holding (issue 18, a lost or silent sensor message; `hold`):
  "topic"   a group left incomplete by a lost message is filled from that topic's previous message
            once a newer message of the same topic arrives (the controller: joint states and base
            estimate come from different nodes, so another topic being ahead proves nothing)
  "sample"  also once a newer group has every topic this one has got (the state estimator, whose
            inputs all come from the comms manager in tick order: in lockstep the next tick is the
            only newer data that will come, so a silent topic would otherwise stall the graph)
A message that arrives after its group was handed out (filled) is still kept to hold from, so a
topic that keeps arriving just late is held from its freshest message, never from one old one.
`held[role]` counts the groups a role was filled in; `held_since[role]` is the stamp (ns) of the
first group of the current run of held groups of that role (None while it arrives).
"""
from __future__ import annotations

from collections import deque
from collections.abc import Iterable

RESTART_NS = 1_000_000_000   # ns: an item this much older than the last group handed out restarts the groups


HOLDS = (None, "topic", "sample")
HISTORY = 64    # items kept per role for holding


class StampGroups:
    def __init__(self, roles: Iterable[str], horizon_ns: int = 0, hold: str | None = None):
        self.roles = frozenset(roles)
        if not self.roles:
            raise ValueError("StampGroups needs at least one role")
        if horizon_ns < 0:
            raise ValueError(f"horizon_ns must be >= 0, got {horizon_ns}")
        self.horizon_ns = int(horizon_ns)
        if hold not in HOLDS:
            raise ValueError(f"hold {hold!r} is not accepted; accepted: None, 'topic', 'sample'")
        self.hold = hold
        # role -> its last HISTORY items (stamp ns, item), oldest first: a group is filled from the
        # newest one stamped before it (a newer one may have come before the group was started)
        self.history: dict[str, deque] = {r: deque(maxlen=HISTORY) for r in self.roles}
        self.newest: dict[str, int] = {}                      # role -> newest stamp ns seen
        self.held = {r: 0 for r in self.roles}
        self.held_since: dict[str, int | None] = {r: None for r in self.roles}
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
            self.newest = {}
            for items in self.history.values():
                items.clear()
        if stamp_ns <= self.last_stamp:
            if self.hold is not None:      # too late for its group, still the freshest to hold from
                self._remember(role, int(stamp_ns), item)
            return []
        self.partial.setdefault(int(stamp_ns), {})[role] = item
        if self.hold is not None:
            self._remember(role, int(stamp_ns), item)
            self._fill()
            if self.held_since[role] is not None and self.held_since[role] < stamp_ns and not any(
                    role not in parts for parts in self.partial.values()):
                self.held_since[role] = None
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

    def _remember(self, role: str, stamp: int, item) -> None:
        """Keep `item` to hold from, in stamp order (one that arrived late goes in its place)."""
        items = self.history[role]
        if items and stamp < items[-1][0]:
            k = len(items)
            while k and items[k - 1][0] > stamp:
                k -= 1
            if len(items) == items.maxlen:
                if k == 0:
                    return
                items.popleft()
                k -= 1
            items.insert(k, (stamp, item))
        else:
            items.append((stamp, item))
        self.newest[role] = max(self.newest.get(role, -1), stamp)

    def _before(self, role: str, stamp: int):
        """The newest item of `role` stamped before `stamp`, or None."""
        for s, item in reversed(self.history[role]):
            if s < stamp:
                return item
        return None

    def _fill(self) -> None:
        """Fill each group's missing roles that are held: "topic", a role with a newer item;
        "sample", every role once each role the group has got has a newer item."""
        for stamp in sorted(self.partial):
            parts = self.partial[stamp]
            missing = self.roles - parts.keys()
            if not missing:
                continue
            # the next tick has come in full but for the same missing topics (not merely one of
            # its messages: in a backlog the missing one may be just behind)
            overtaken = self.hold == "sample" and any(
                s > stamp and parts.keys() <= later.keys() for s, later in self.partial.items())
            for role in missing:
                if not (overtaken or self.newest.get(role, -1) > stamp):
                    continue
                held = self._before(role, stamp)
                if held is None:
                    continue
                parts[role] = held
                self.held[role] += 1
                if self.held_since[role] is None:
                    self.held_since[role] = stamp

    def skip_through(self, stamp_ns: int) -> None:
        """Ignore every item stamped at or before `stamp_ns`: the next group is the first one
        entirely after it."""
        for s in [s for s in self.partial if s <= stamp_ns]:
            del self.partial[s]
        self.last_stamp = max(self.last_stamp, int(stamp_ns))

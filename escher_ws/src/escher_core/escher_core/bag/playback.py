"""Playback timing of a bag, independent of ROS: which time window to play, and when (wall
clock, s) each message is due at a given rate, with pause and resume."""
from __future__ import annotations

from dataclasses import dataclass

from escher_core.bag.reader import BagInfo


@dataclass(frozen=True)
class PlaybackWindow:
    """Log-time window [start_ns, stop_ns) of a bag to play."""
    start_ns: int
    stop_ns: int | None


def playback_window(info: BagInfo, start_offset: float = 0.0, duration: float = 0.0
                    ) -> PlaybackWindow:
    """start_offset (s after the first message) and duration (s; 0 = to the end) -> window."""
    if start_offset < 0.0:
        raise ValueError(f"start_offset must be >= 0 s, got {start_offset}")
    if duration < 0.0:
        raise ValueError(f"duration must be >= 0 s (0 = to the end), got {duration}")
    if info.message_count and start_offset > info.duration:
        raise ValueError(f"start_offset {start_offset} s is past the bag's end ({info.duration:.3f} s)")
    start = info.start_ns + round(start_offset * 1e9)
    stop = start + round(duration * 1e9) if duration > 0.0 else None
    return PlaybackWindow(start, stop)


class Pacer:
    """Maps bag log time to wall time: a message at t_bag is due at
    wall0 + (t_bag - bag0) / rate, shifted by the time spent paused."""

    def __init__(self, rate: float, bag0_ns: int, wall0: float) -> None:
        if not rate > 0.0:
            raise ValueError(f"rate must be > 0 (1.0 = recorded speed), got {rate}")
        self.rate = rate
        self.bag0_ns = bag0_ns
        self.wall0 = wall0
        self._paused_at: float | None = None

    @property
    def paused(self) -> bool:
        return self._paused_at is not None

    def due(self, t_bag_ns: int) -> float:
        """Wall time (s) at which the message logged at t_bag_ns is to be published."""
        return self.wall0 + (t_bag_ns - self.bag0_ns) * 1e-9 / self.rate

    def bag_time(self, wall: float) -> int:
        """Bag log time (ns) that corresponds to wall time wall (s)."""
        if self._paused_at is not None:
            wall = self._paused_at
        return self.bag0_ns + round((wall - self.wall0) * self.rate * 1e9)

    def pause(self, wall: float) -> None:
        if self._paused_at is None:
            self._paused_at = wall

    def resume(self, wall: float) -> None:
        if self._paused_at is not None:
            self.wall0 += wall - self._paused_at
            self._paused_at = None

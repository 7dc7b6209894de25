"""QoS profiles as stored in a bag (rosbags `Qos`, the rosbag2 `offered_qos_profiles` record).

Plain data without rclpy: the nodes convert to and from `rclpy.qos.QoSProfile`.
"""
from __future__ import annotations

from collections.abc import Sequence

from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness, QosReliability,
                                QosTime)

_INFINITE = QosTime(0, 0)  # rosbag2 writes 0/0 for "default / infinite" durations


def make_qos(*, reliability: str = "reliable", durability: str = "volatile",
             history: str = "keep_last", depth: int = 10) -> Qos:
    """A Qos from names ('reliable'/'best_effort', 'volatile'/'transient_local',
    'keep_last'/'keep_all') and a history depth (messages)."""
    try:
        return Qos(
            history=QosHistory[history.upper()],
            depth=int(depth),
            reliability=QosReliability[reliability.upper()],
            durability=QosDurability[durability.upper()],
            deadline=_INFINITE,
            lifespan=_INFINITE,
            liveliness=QosLiveliness.AUTOMATIC,
            liveliness_lease_duration=_INFINITE,
            avoid_ros_namespace_conventions=False,
        )
    except KeyError as err:
        raise ValueError(
            f"unknown QoS policy value {err.args[0]!r}; accepted: reliability reliable|best_effort, "
            "durability volatile|transient_local, history keep_last|keep_all") from None


def replay_qos(offered: Sequence[Qos], depth: int = 1000) -> Qos:
    """The QoS a player offers for a topic recorded with these publisher profiles.

    Reliable unless a recorded publisher was best effort. Transient local when any recorded
    publisher was (latched state is replayed latched), keeping as many samples as the recorded
    depth, or 1 when discovery did not report it (history UNKNOWN, depth 0). Other topics keep the
    last `depth` messages (at least the recorded depth), so that reliable repair can still resend
    a sample after a subscriber stalled.
    """
    best_effort = any(q.reliability == QosReliability.BEST_EFFORT for q in offered)
    latched = any(q.durability == QosDurability.TRANSIENT_LOCAL for q in offered)
    known = [q.depth for q in offered if q.history == QosHistory.KEEP_LAST and q.depth > 0]
    keep = max(known, default=1) if latched else max([depth, *known])
    return make_qos(reliability="best_effort" if best_effort else "reliable",
                    durability="transient_local" if latched else "volatile", depth=keep)


def record_qos(offered: Sequence[Qos], depth: int = 10000) -> Qos:
    """The QoS a recorder subscribes with so that it matches every recorded publisher and loses
    nothing: reliable unless some publisher is best effort (a reliable reader never matches a best
    effort writer); transient local only when every publisher is (so latched samples arrive and
    volatile publishers still match); keep-last with a deep history (depth messages)."""
    best_effort = any(q.reliability == QosReliability.BEST_EFFORT for q in offered)
    latched = bool(offered) and all(q.durability == QosDurability.TRANSIENT_LOCAL for q in offered)
    return make_qos(reliability="best_effort" if best_effort else "reliable",
                    durability="transient_local" if latched else "volatile", depth=depth)

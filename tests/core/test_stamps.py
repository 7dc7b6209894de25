"""Grouping messages of one tick by stamp (escher_core.stamps): complete groups in stamp order,
in whatever order their items arrive; incomplete ones given up after the horizon; time only forward."""
from __future__ import annotations

import pytest

from escher_core.stamps import StampGroups

MS = 1_000_000


def test_a_group_completes_whatever_order_its_items_arrive_in():
    g = StampGroups(("joints", "odom"))
    assert g.add("odom", 3 * MS, "o3") == []
    assert g.add("joints", 3 * MS, "j3") == [(3 * MS, {"odom": "o3", "joints": "j3"})]
    assert g.add("joints", 4 * MS, "j4") == []
    assert g.add("odom", 4 * MS, "o4") == [(4 * MS, {"joints": "j4", "odom": "o4"})]
    assert g.dropped == 0


def test_a_complete_group_waits_for_an_older_incomplete_one_until_the_horizon():
    g = StampGroups(("joints", "odom"), horizon_ns=2 * MS)
    g.add("joints", 1 * MS, "j1")                     # its odometry never comes
    g.add("joints", 2 * MS, "j2")
    assert g.add("odom", 2 * MS, "o2") == []          # waits: 1 ms is within the horizon of 2 ms
    g.add("joints", 3 * MS, "j3")
    done = g.add("joints", 4 * MS, "j4")              # 3 ms newer than the oldest: it is given up
    assert [s for s, _ in done] == [2 * MS] and g.dropped == 1
    assert g.add("odom", 1 * MS, "o1") == []          # too late: time only moves forward
    assert g.add("odom", 3 * MS, "o3") == [(3 * MS, {"joints": "j3", "odom": "o3"})]


def test_with_no_horizon_a_newer_item_gives_up_the_older_groups_at_once():
    g = StampGroups(("joints", "odom"))
    g.add("joints", 1 * MS, "j1")
    assert g.add("joints", 2 * MS, "j2") == [] and g.dropped == 1
    assert g.add("odom", 1 * MS, "o1") == []
    assert g.add("odom", 2 * MS, "o2") == [(2 * MS, {"joints": "j2", "odom": "o2"})]


def test_time_going_back_by_more_than_a_second_starts_afresh():
    g = StampGroups(("joints", "odom"))
    g.add("joints", 5000 * MS, "j")
    g.add("odom", 5000 * MS, "o")
    assert g.add("joints", 4500 * MS, "late") == []                 # within a second: ignored
    g.add("joints", 2 * MS, "j2")                                    # a reset: from here on
    assert g.add("odom", 2 * MS, "o2") == [(2 * MS, {"joints": "j2", "odom": "o2"})]


def test_skip_through_and_bad_roles():
    g = StampGroups(("a", "b"))
    g.add("a", 5 * MS, 1)
    g.skip_through(5 * MS)
    assert g.add("b", 5 * MS, 2) == [] and g.dropped == 0
    with pytest.raises(ValueError, match="unknown role 'c'; accepted: a, b"):
        g.add("c", 6 * MS, 3)
    assert g.partial == {}                            # the refused item changed nothing
    with pytest.raises(ValueError, match="at least one role"):
        StampGroups(())


def test_hold_topic_fills_a_lost_message_from_its_previous_once_a_newer_one_arrives():
    g = StampGroups(("joints", "odom"), horizon_ns=5 * MS, hold="topic")
    assert [s for s, _ in g.add("odom", 1 * MS, "o1") + g.add("joints", 1 * MS, "j1")] == [1 * MS]
    g.add("odom", 2 * MS, "o2")                       # joints 2 ms is lost
    assert g.add("odom", 3 * MS, "o3") == []          # another topic ahead proves nothing
    done = g.add("joints", 3 * MS, "j3")              # a newer joint state: 2 ms gets j1
    assert done == [(2 * MS, {"odom": "o2", "joints": "j1"}), (3 * MS, {"odom": "o3", "joints": "j3"})]
    assert g.held == {"joints": 1, "odom": 0} and g.dropped == 0
    assert g.held_since["joints"] is None             # it arrives again


def test_hold_sample_fills_a_silent_topic_once_the_others_are_newer():
    g = StampGroups(("joints", "imu", "ft"), horizon_ns=20 * MS, hold="sample")
    for role in ("joints", "imu", "ft"):
        g.add(role, 1 * MS, f"{role}1")
    g.add("joints", 2 * MS, "j2")
    g.add("imu", 2 * MS, "i2")                        # ft silent from 2 ms on
    g.add("joints", 3 * MS, "j3")
    done = g.add("imu", 3 * MS, "i3")                 # every topic of 2 ms has a newer one
    assert done == [(2 * MS, {"joints": "j2", "imu": "i2", "ft": "ft1"})]
    assert g.held["ft"] == 1 and g.held_since["ft"] == 2 * MS
    g.add("joints", 4 * MS, "j4")
    assert g.add("imu", 4 * MS, "i4")[0][1]["ft"] == "ft1"     # still the last one received
    assert g.held_since["ft"] == 2 * MS
    g.add("ft", 5 * MS, "ft5")
    g.add("joints", 5 * MS, "j5")
    assert g.add("imu", 5 * MS, "i5") == [(5 * MS, {"ft": "ft5", "joints": "j5", "imu": "i5"})]
    assert g.held_since["ft"] is None


def test_an_unknown_hold_is_refused():
    with pytest.raises(ValueError, match="accepted: None, 'topic', 'sample'"):
        StampGroups(("a",), hold="always")


def test_hold_topic_fills_a_group_started_after_its_missing_topic_moved_on():
    g = StampGroups(("joints", "odom"), horizon_ns=5 * MS, hold="topic")
    g.add("joints", 1 * MS, "j1")
    g.add("odom", 1 * MS, "o1")
    g.add("joints", 3 * MS, "j3")                     # joints 2 ms lost; its odometry comes later
    done = g.add("odom", 2 * MS, "o2")
    assert done == [(2 * MS, {"odom": "o2", "joints": "j1"})]
    assert g.add("odom", 3 * MS, "o3") == [(3 * MS, {"joints": "j3", "odom": "o3"})]


def test_a_topic_that_keeps_arriving_late_is_held_from_its_freshest_message():
    """A backlog (the sim free-running in joint hold) can put one topic a tick behind the others
    for good: each of its groups is filled before its own message comes. The late messages are
    still what holds are filled from; before, they were dropped, and one old reading stood in for
    57 s of a CI run (the state estimator took it for a frozen IMU)."""
    g = StampGroups(("joints", "imu"), horizon_ns=20 * MS, hold="sample")
    g.add("joints", 1 * MS, "j1")
    assert g.add("imu", 1 * MS, "i1")
    groups = []
    for k in range(2, 7):
        groups += g.add("joints", k * MS, f"j{k}")       # fills the group of k - 1 ms
        groups += g.add("imu", (k - 1) * MS, f"i{k - 1}")   # a tick late: its group is gone
    assert [(s // MS, parts["imu"]) for s, parts in groups] == [(2, "i1"), (3, "i2"), (4, "i3"), (5, "i4")]
    assert g.held["imu"] == 4

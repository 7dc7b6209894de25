"""The recorder taking every topic of the demo, over real DDS (tools/bag_durability.py): the
demo's publishers (sensors, effort commands, controller status at 1 kHz; ground truth at the
comms manager's 100 Hz; estimator progress, result, motion state) from their own processes to the
real bag_recorder, for RECORD_SECONDS (default 10 s; the acceptance run is 60 s:
ESCHER_BAG_DURABLE_SECONDS=60); then the same graph with the recorder SIGKILLed half way.

Bounds: no message lost; the recorder's peak RSS under RECORDER_RSS_MB (about 110 MB: rclpy, the
type store, DDS histories and the publishers' shared-memory segments it maps; its own buffers are
one 1 MB chunk) and less than RECORDER_GROWTH_MB of growth after its first 5 s; after the SIGKILL,
at least READABLE_FRACTION of what it had recorded is readable (the issue: 25 s of 30 s), every
/joint_states tick of it.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from escher_core import topics
from tests.graph.support import ROOT, domain

pytestmark = pytest.mark.dds

RECORDER_RSS_MB = 160.0
RECORDER_GROWTH_MB = 25.0
RECORD_SECONDS = float(os.environ.get("ESCHER_BAG_DURABLE_SECONDS", "10"))
READABLE_FRACTION = 25.0 / 30.0


def test_recorder_takes_every_demo_topic_at_1khz_in_bounded_memory_and_survives_sigkill():
    assert domain("bag_durability_kill") == domain("bag_durability") + 1   # the tool's kill run
    out = subprocess.run([sys.executable, str(ROOT / "tools" / "bag_durability.py"),
                          "--seconds", str(RECORD_SECONDS), "--kill-after", str(RECORD_SECONDS / 2),
                          "--ground-truth-rate", "100", "--domain", str(domain("bag_durability")),
                          "--json"], capture_output=True, text=True, timeout=600 + 4 * RECORD_SECONDS)
    assert out.returncode == 0, out.stderr[-3000:]
    report = json.loads(out.stdout.strip().splitlines()[-1])
    complete, killed = report["complete"], report["kill"]
    print(json.dumps({"complete": {k: v for k, v in complete.items() if k != "topics"},
                      "kill": killed}, indent=1))
    assert complete["recorder_exit"] == 0
    rows = complete["topics"]
    assert len(rows) == 17 and all(r["check"] == "count" for r in rows.values())
    assert {t: r["missing"] for t, r in rows.items() if r["missing"]} == {}
    assert complete["dds_lost_total"] == 0
    assert rows[topics.absolute(topics.JOINT_STATES)]["recorded"] == round(RECORD_SECONDS * 1000)
    assert complete["rss"]["peak_hwm_mb"] < RECORDER_RSS_MB
    assert complete["rss"]["growth_after_5s_mb"] < RECORDER_GROWTH_MB
    assert killed["joint_states_contiguous"]
    assert killed["joint_states_seconds"] >= READABLE_FRACTION * killed["killed_after_s"]
    assert killed["truncated"]["seconds"] >= READABLE_FRACTION * killed["killed_after_s"]
    assert killed["bag_info_exit"] == 1 and "truncated" in killed["bag_info_stderr"]

"""`escher bag info|estimate` on the bag of a recorder killed with SIGKILL: they read its complete
chunks, give what they hold (the shipped sample's estimate to the last bit) and say in one line
on stderr that it was truncated and how much was recovered (exit status 1)."""
from __future__ import annotations

import json
import signal
import subprocess
import sys

from escher_core import paths
from escher_core.bag import BagReader

SAMPLE = paths.repo_root() / "bags" / "escher_k2_estimate.mcap"
SAMPLE_MU_S = 0.39573656170330224   # `escher bag estimate` of the shipped sample
ESCHER = [sys.executable, "-m", "escher_bringup.cli", "bag"]


def killed_copy(dst, until_s: float) -> subprocess.CompletedProcess:
    """The sample's messages written by a BagWriter that is killed with SIGKILL (after a flush)
    once the log time passes until_s after the first message (0: after the last)."""
    return subprocess.run([sys.executable, "-m", "tests.core.bag.killed_writers", "copy",
                           str(SAMPLE), str(dst), str(until_s)],
                          capture_output=True, text=True, timeout=300)


def escher(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*ESCHER, *args], capture_output=True, text=True, timeout=600)


def test_info_and_estimate_read_a_killed_recording_and_say_it_was_truncated(tmp_path):
    out = killed_copy(tmp_path / "run", 0.0)
    assert out.returncode == -signal.SIGKILL, out.stderr
    info = escher("info", str(tmp_path / "run"))
    assert info.returncode == 1 and "Traceback" not in info.stderr
    [line] = info.stderr.strip().splitlines()
    with BagReader(SAMPLE) as r:
        whole = r.info()
    assert "truncated" in line and f"recovered {whole.message_count} messages" in line
    assert f"{whole.duration:.3f} s" in line
    assert f"messages:  {whole.message_count}" in info.stdout
    est = escher("estimate", "--json", str(tmp_path / "run"))
    assert est.returncode == 1, est.stderr
    assert json.loads(est.stdout)["mu_s"] == SAMPLE_MU_S   # the same estimate, to the last bit
    [line] = est.stderr.strip().splitlines()
    assert line.startswith("escher bag estimate: warning: bag ") and "truncated" in line


def test_estimate_on_a_recording_killed_mid_run_is_a_clear_error(tmp_path):
    with BagReader(SAMPLE) as r:
        half = r.info().duration / 2
    out = killed_copy(tmp_path / "run", half)
    assert out.returncode == -signal.SIGKILL, out.stderr
    est = escher("estimate", str(tmp_path / "run"))
    assert est.returncode == 1 and "Traceback" not in est.stderr
    [line] = est.stderr.strip().splitlines()
    assert "error" in line and "truncated" in line and "recovered" in line

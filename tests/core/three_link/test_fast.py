"""The fast method (escher_core.estimation.fast) on the three-link arm of thesis 5.3: Table 5.1's
three settings within 1 % of the simulated mu_s in at most 3 s each, mu_k within 5 %, and a value
off any grid; the CLI's `--method fast`."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from escher_core.three_link import run_table, run_three_link

ROOT = Path(__file__).resolve().parents[3]


def test_table_5_1_settings_within_one_percent_in_three_seconds():
    rows = run_table(method="fast")
    assert [row["simulation"] for row, _ in rows] == ["I", "II", "III"]
    for row, run in rows:
        r = run.result
        assert r.reason == "slip" and r.method == "fast"
        assert abs(r.mu_s - row["mu_s"]) <= 0.01 * row["mu_s"], (row, r.mu_s)
        assert r.mu_s <= row["mu_s"] * 1.01
        assert r.duration <= 3.0
        assert abs(r.mu_k - row["mu_k"]) <= 0.05 * row["mu_k"]
        assert 0 < r.mu_s_sigma < 0.01 * row["mu_s"]


def test_off_grid_value_and_thesis_mode_untouched():
    fast = run_three_link(0.6173, 0.45, 10.0, method="fast", rate=4.0)
    assert fast.result.mu_s == pytest.approx(0.6173, rel=0.01)
    assert fast.summary()["method"] == "fast" and fast.summary()["rate"] == 4.0
    steps = run_three_link(0.36125, 0.19125, 5.0, 0.55)
    assert steps.result.mu_s == pytest.approx(0.330, abs=1e-4) and steps.method == "steps"
    with pytest.raises(ValueError, match="step"):
        run_three_link(0.3, 0.2, 5.0)
    with pytest.raises(ValueError, match="accepted: steps, fast"):
        run_three_link(0.3, 0.2, 5.0, 0.1, method="bisect")


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "escher_bringup.cli", "three-link", *args],
                          capture_output=True, text=True, timeout=120, cwd=ROOT)


def test_cli_method_fast_table_json():
    out = _cli("--method", "fast", "--table", "--json")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert d["all_agree"] is True and len(d["rows"]) == 3
    assert all(abs(r["error_percent"]) <= 1.0 and r["duration_s"] <= 3.0 for r in d["rows"])


@pytest.mark.parametrize("args, word", [
    (["--method", "fast", "--table", "--step", "0.1"], "--rate"),
    (["--rate", "3", "--table"], "--method fast"),
    (["--method", "slow", "--table"], "--method"),
    (["--method", "fast", "--table", "--rate", "-1"], "--rate"),
])
def test_cli_refuses(args, word):
    out = _cli(*args)
    assert out.returncode != 0 and word in out.stderr and out.stdout == ""

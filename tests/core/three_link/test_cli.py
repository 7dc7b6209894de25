"""`escher three-link` (escher_bringup/commands, on escher_core.three_link): JSON, plot, bad input."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
ESCHER = [sys.executable, "-m", "escher_bringup.cli", "three-link"]


def _cli(*args, timeout=120):
    return subprocess.run(ESCHER + list(args), capture_output=True, text=True, timeout=timeout,
                          cwd=ROOT)


def test_cli_json_and_plot(tmp_path):
    png = tmp_path / "fig.png"
    out = _cli("--mu-s", "0.36125", "--mu-k", "0.19125", "--normal-force", "5", "--step", "0.55",
               "--json", "--plot", str(png))
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    for key in ("mu_s_estimate", "mu_s_true", "error_percent", "f_t_max", "f_n_at_max",
                "duration_s", "slip_detected"):
        assert key in d
    assert d["mu_s_estimate"] == pytest.approx(0.330, abs=1e-4)   # 1.65 N / 5 N (Table 5.1: 0.330)
    assert d["error_percent"] == pytest.approx((0.33 - 0.36125) / 0.36125 * 100, abs=0.05)
    assert d["slip_detected"] is True and d["duration_s"] == pytest.approx(4.0)
    assert png.stat().st_size > 10_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("args, word", [
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "0", "--step", "0.1"], "--normal-force"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "-5", "--step", "0.1"], "--normal-force"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "5", "--step", "0"], "--step"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "5", "--step", "-0.1"], "--step"),
    (["--mu-s", "0.3", "--mu-k", "0.5", "--normal-force", "5", "--step", "0.1"], "--mu-k"),
    (["--mu-s", "nan", "--mu-k", "0.2", "--normal-force", "5", "--step", "0.1"], "--mu-s"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "nan", "--step", "0.1"], "--normal-force"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "5", "--step", "inf"], "--step"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--step", "0.1"], "--normal-force"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "5", "--step"], "--step"),
    (["--mu-k", "0.2", "--normal-force", "5", "--step", "0.1"], "--mu-s"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "5", "--step", "0.1", "--period", "0"],
     "--period"),
    (["--mu-s", "0.3", "--mu-k", "0.2", "--normal-force", "5", "--step", "0.1", "--plot",
      "/nonexistent/folder/x.png"], "--plot"),
    (["--table", "--step", "0.1"], "--step"),
])
def test_cli_rejects_bad_input(args, word):
    out = _cli(*args, timeout=60)
    assert out.returncode != 0
    assert word in out.stderr
    assert "Traceback" not in out.stderr and out.stdout == ""

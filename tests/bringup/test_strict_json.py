"""`--json` outputs are strict JSON (issue 17): a non-finite number is null, never NaN or Infinity,
and an error with --json is {"success": false, "error": ...} on stdout, bad arguments included.
Each output is parsed with a parser that refuses NaN, Infinity and -Infinity."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from escher_core import paths
from escher_core.bag.trim import RESULT, RUN_TOPICS, trim_bag

ESCHER = [sys.executable, "-m", "escher_bringup.cli"]
SAMPLE = paths.repo_root() / "bags" / "escher_k2_estimate.mcap"


def strict_loads(text: str):
    """json.loads refusing the non-standard constants Python's json writes for nan and inf."""
    def refuse(name):
        raise ValueError(f"not strict JSON: {name}")
    return json.loads(text, parse_constant=refuse)


def escher(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([*ESCHER, *args], capture_output=True, text=True, timeout=300)


def test_the_strict_parser_refuses_nan():
    with pytest.raises(ValueError, match="NaN"):
        strict_loads(json.dumps({"x": float("nan")}))


def test_bag_estimate_of_a_run_cut_before_its_result_says_null(tmp_path):
    """A recording that ends before the live result was published: the re-estimate has no live
    mu_s to compare with (NaN inside), which the JSON says as null. The sample bag ships in bags/."""
    assert SAMPLE.exists(), f"the shipped sample bag {SAMPLE} is missing"
    cut = tmp_path / "no_result.mcap"
    trim_bag(SAMPLE, cut, [t for t in RUN_TOPICS if t != RESULT], 0, 2 ** 62)
    out = escher("bag", "estimate", "--json", str(cut))
    assert out.returncode == 0, out.stderr
    data = strict_loads(out.stdout)
    assert data["live_mu_s"] is None
    assert data["success"] is True and 0.3 < data["mu_s"] < 0.6      # the re-estimate itself ran


def test_a_bag_error_with_json_is_a_json_object_on_stdout(tmp_path):
    missing = tmp_path / "nothing_here"
    for command in ("info", "estimate"):
        out = escher("bag", command, "--json", str(missing))
        assert out.returncode == 1 and "does not exist" in out.stderr
        data = strict_loads(out.stdout)
        assert data["success"] is False and str(missing) in data["error"] and "does not exist" in data["error"]


@pytest.mark.parametrize("argv,says", [
    (["three-link", "--json", "--mu-s", "0.5"], "--normal-force"),
    (["three-link", "--json", "--mu-s", "0.3", "--mu-k", "0.4", "--normal-force", "5", "--step", "0.1"],
     "must not exceed"),
    (["three-link", "--json", "--mu-s", "nan"], "--mu-s must be finite"),
    (["support-region", "--json"], "exactly one of --contacts"),
    (["demo", "--json", "--mu-s", "0.3", "--mu-k", "0.4"], "must not exceed"),   # refused before any node starts
    (["demo", "--json", "--hand", "left_hand"], "accepted --hand: right_hand"),
])
def test_bad_arguments_with_json_are_a_json_object_on_stdout(argv, says):
    out = escher(*argv)
    assert out.returncode == 2, (out.stdout, out.stderr)
    assert says in out.stderr
    data = strict_loads(out.stdout)
    assert data == {"success": False, "error": data["error"]} and says in data["error"]


def test_without_json_an_error_prints_nothing_on_stdout(tmp_path):
    out = escher("bag", "info", str(tmp_path / "nothing_here"))
    assert out.returncode == 1 and out.stdout == "" and "does not exist" in out.stderr

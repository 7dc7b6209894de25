"""`escher support-region`: a contacts file, JSON, plots, the thesis table, and bad input (exit 2)."""
import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from escher_core.support.polygon import polygon_area

ESCHER = [sys.executable, "-m", "escher_bringup.cli", "support-region"]

STANCE = {"mass": 77.0, "contacts": [
    {"name": "left_foot", "position": [-0.11, 0.1, 0.0], "rpy": [0, 0, 0], "half_extents": [0.11, 0.06],
     "mu": 0.8, "max_normal_force": None},
    {"name": "right_foot", "position": [-0.11, -0.1, 0.0], "rpy": [0, 0, 0.2],
     "half_extents": [0.11, 0.06], "mu": 0.8, "max_normal_force": None},
    {"name": "left_hand", "position": [0.4, 0.4, 1.2], "rpy": [1.5707963, 0, 0],
     "half_extents": [0.04, 0.04], "mu": 0.5, "max_normal_force": 150.0}]}


def _cli(*args):
    return subprocess.run(ESCHER + [str(a) for a in args], capture_output=True, text=True, timeout=120)


def _write(tmp_path, data, name="contacts.yaml"):
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return path


def test_json_region_and_plot(tmp_path):
    png = tmp_path / "region.png"
    out = _cli("--contacts", _write(tmp_path, STANCE), "--json", "--plot", png)
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    v = np.array(r["vertices"])
    assert r["status"] == "ok" and r["area_m2"] > 0.1
    assert polygon_area(v) == pytest.approx(r["area_m2"], rel=1e-9)     # CCW: positive area
    assert "iterative projection" in r["method"] and r["solve_time_ms"] > 0
    assert png.stat().st_size > 10_000
    # the plot's layers: feet only < normal-only < full
    layers = r["plot_areas_m2"]
    assert layers["feet only"] < layers["normal-only (hands mu = 0)"] < layers["full region"]


def test_outer_pyramid_is_larger(tmp_path):
    path = _write(tmp_path, STANCE)
    inner = json.loads(_cli("--contacts", path, "--json").stdout)
    outer = json.loads(_cli("--contacts", path, "--json", "--friction", "outer").stdout)
    assert outer["friction_pyramid"] == "outer" and outer["area_m2"] > inner["area_m2"]


def test_infeasible_set_reports_zero_area(tmp_path):
    data = {"mass": 77.0, "contacts": [dict(STANCE["contacts"][2], mu=0.0, max_normal_force=None)]}
    out = _cli("--contacts", _write(tmp_path, data), "--json")
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    assert r["area_m2"] == 0.0 and r["status"] == "infeasible" and r["vertices"] == []
    text = _cli("--contacts", _write(tmp_path, data))
    assert "infeasible" in text.stdout and "no static equilibrium" in text.stdout


def _bad(**change):
    data = json.loads(json.dumps(STANCE))
    for key, value in change.items():
        if key == "mass":
            data["mass"] = value
        else:
            data["contacts"][2][key] = value
    return data


@pytest.mark.parametrize("data, words", [
    ("mass: 77\ncontacts: [\n  - name: x", "not valid YAML"),
    ("- 1\n- 2\n", "must be a mapping"),
    ({"mass": 77.0}, "missing key 'contacts'"),
    (_bad(mass=0), "mass must be a finite number > 0 kg"),
    (_bad(mu=-0.2), "contacts[2] (left_hand): contact 'left_hand': mu must be a finite number >= 0"),
    (_bad(mu="high"), "mu must be a finite number >= 0"),
    (_bad(rpy=[0, 0]), "rpy must be 3 finite numbers"),
    (_bad(max_normal_force=-5), "max_normal_force must be a finite number > 0 N or null"),
    (_bad(colour="red"), "unknown key(s) colour"),
    (_bad(name="left_foot"), "names must be unique"),
])
def test_bad_file_gives_one_line_and_exit_2(tmp_path, data, words):
    out = _cli("--contacts", _write(tmp_path, data))
    assert out.returncode == 2
    assert out.stdout == ""
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], out.stderr


def test_missing_file_and_bad_arguments_exit_2(tmp_path):
    missing = _cli("--contacts", tmp_path / "nope.yaml")
    assert missing.returncode == 2 and "cannot read" in missing.stderr
    both = _cli("--contacts", _write(tmp_path, STANCE), "--table")
    assert both.returncode == 2 and "exactly one" in both.stderr
    plot = _cli("--contacts", _write(tmp_path, STANCE), "--plot", tmp_path / "no" / "x.png")
    assert plot.returncode == 2 and "does not exist" in plot.stderr


def test_table_json_has_the_thesis_rows_and_assumptions():
    out = _cli("--table", "--json")
    assert out.returncode == 0, out.stderr
    t = json.loads(out.stdout)
    cases = [r["case"] for r in t["rows"]]
    for case in ("5.1 b", "5.1 c", "5.1 d", "5.14 a", "5.14 b", "5.14 (mu 0.481)"):
        assert case in cases
    for r in t["rows"]:
        assert r["thesis_percent"] is not None and r["note"]
        assert "thesis_method_percent" in r and "exact_inner_percent" in r
    rows = {r["case"]: r for r in t["rows"]}
    assert abs(rows["5.1 b"]["exact_inner_percent"]) < 1.0        # feet only = their polygon
    assert rows["5.1 d"]["exact_inner_percent"] is None and "unbounded" in rows["5.1 d"]["note"]
    text = " ".join(t["assumptions"])
    assert "0.22 x 0.12 m" in text and "normal force" in text

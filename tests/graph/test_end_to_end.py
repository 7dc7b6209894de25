"""The whole story as a user runs it (issues 6 and 7): `escher demo` launches the four nodes as
separate processes over DDS, stands, puts the palm on the box, estimates mu_s from the ankle
sensors, widens the controller's cone; the recorded bag re-estimates offline to the same value."""
from __future__ import annotations

import json
import subprocess
import sys
import xml.etree.ElementTree as ET
from collections import Counter

import pytest

from escher_core import paths, topics
from escher_core.bag.reader import read_messages
from escher_core.locomotion.report import POSITION_TOLERANCE, YAW_TOLERANCE
from escher_core.model import names
from tests.graph.support import domain, ros_env

pytestmark = [pytest.mark.dds, pytest.mark.slow]
MU_S, MU_K = 0.5, 0.4
WINDOW = (0.45, 0.505)          # thesis 5.4.2: 0.481 for mu_s 0.5


def escher(*args: str, domain_id: int, timeout: float = 2400) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "escher_bringup.cli", *args], capture_output=True, text=True,
                          timeout=timeout, env=ros_env(domain_id))


def demo(domain_id: int, *args: str) -> dict:
    out = escher("demo", "--json", "--mu-s", str(MU_S), "--mu-k", str(MU_K), *args, domain_id=domain_id)
    assert out.returncode == 0, out.stderr[-4000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    folder = tmp_path_factory.mktemp("e2e")
    result = demo(domain("end_to_end"), "--normal-force", "15", "--step", "0.5", "--record", str(folder / "run"),
                  "--plot", str(folder / "run.png"))
    return result, folder


def test_estimate_lies_in_the_thesis_window_and_widens_the_cone(recorded):
    result, folder = recorded
    assert result["success"] and not result["fell"]
    assert WINDOW[0] <= result["mu_s_estimate"] <= WINDOW[1]
    assert result["controller_mu_before"] == pytest.approx(0.2)
    assert result["controller_mu_after"] == pytest.approx(result["mu_s_estimate"], abs=1e-12)
    assert (folder / "run.png").stat().st_size > 10_000
    # issue 14: the wider cone widens the static-equilibrium region of the same stance (only mu differs)
    before, after = result["support_area_before_m2"], result["support_area_after_m2"]
    print(f"support region {before:.4f} -> {after:.4f} m^2 ({100 * (after / before - 1):+.1f} %); published "
          f"{result['support_area_published_before_m2']} -> {result['support_area_published_after_m2']}")
    assert after > before * 1.01
    assert result["support_area_published_before_m2"] > 0.0 and result["support_area_published_after_m2"] > 0.0


def test_offline_estimate_of_the_recorded_run_equals_the_live_one(recorded):
    result, folder = recorded
    out = escher("bag", "estimate", str(folder / "run"), "--json", domain_id=domain("end_to_end_offline"), timeout=600)
    assert out.returncode == 0, out.stderr
    offline = json.loads(out.stdout)
    assert offline["mu_s"] == pytest.approx(result["mu_s_estimate"], abs=1e-6)
    assert offline["live_mu_s"] == pytest.approx(result["mu_s_estimate"], abs=1e-12)


def test_a_large_step_underestimates():
    result = demo(domain("end_to_end_large_step"), "--normal-force", "15", "--step", "2.0")   # thesis 5.4.2: 0.429 at k = 2 N
    assert result["success"] and not result["fell"]
    assert result["mu_s_estimate"] < MU_S
    assert result["controller_mu_after"] == pytest.approx(result["mu_s_estimate"], abs=1e-12)


@pytest.mark.timeout(2400)         # the walk and the whole demo: over the suite's 600 s on a loaded machine
def test_walking_in_from_1_m_back_then_estimating_lands_in_the_same_window():
    result = demo(domain("walk_in_demo"), "--normal-force", "15", "--step", "0.5", "--walk-in", "1.0")
    walk = result["walk_in"]                                 # measured on the ground truth by the command
    assert walk["success"] and not walk["fell"] and walk["distance_m"] == pytest.approx(1.0, abs=POSITION_TOLERANCE)
    assert walk["final_position_error_m"] <= POSITION_TOLERANCE and walk["final_yaw_error_deg"] <= YAW_TOLERANCE
    assert result["success"] and not result["fell"]
    assert WINDOW[0] <= result["mu_s_estimate"] <= WINDOW[1]
    assert result["controller_mu_after"] == pytest.approx(result["mu_s_estimate"], abs=1e-12)


def frame_ids(msg, found: set[str]) -> None:
    """Every header.frame_id and child_frame_id in `msg` (a deserialized bag message), nested ones too."""
    for name in getattr(msg, "__dataclass_fields__", ()):
        value = getattr(msg, name)
        if name in ("frame_id", "child_frame_id") and isinstance(value, str):
            found.add(value)
        elif isinstance(value, (list, tuple)):
            for item in value:
                frame_ids(item, found)
        elif hasattr(value, "__dataclass_fields__"):
            frame_ids(value, found)


def test_every_frame_id_in_the_recorded_bag_is_a_link_of_the_urdf(recorded):
    """Issue 17: frames on the wire are URDF links (or the world frame), so tf and visualisers place
    them; an empty frame_id is a header that names no frame (JointState, MotionState)."""
    _, folder = recorded
    links = {e.get("name") for e in ET.parse(paths.robot_description("escher.urdf")).getroot().iter("link")}
    seen, per_topic = {}, Counter()
    for topic, _, msg in read_messages(folder / "run"):
        if per_topic[topic] >= 50:          # the first 50 of each topic: a run's frames do not change
            continue
        per_topic[topic] += 1
        found: set[str] = set()
        frame_ids(msg, found)
        for f in found:
            seen.setdefault(f, topic)
    assert per_topic["/" + topics.TF] > 0 and per_topic["/" + topics.TF_STATIC] > 0, per_topic
    strays = {f: t for f, t in seen.items() if f not in links | {names.WORLD_FRAME, ""}}
    assert not strays, f"frame ids that are no link of escher.urdf (frame: first topic): {strays}"
    assert {"l_ankle_ft", "r_ankle_ft", "pelvis_imu", "pelvis"} <= set(seen), seen

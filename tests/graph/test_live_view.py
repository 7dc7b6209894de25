"""The live view in a real headless Chromium: with the comms manager (standing) and the
robot_state_publisher running, the page at http://127.0.0.1:PORT shows the robot standing (a tall
solid figure where the camera looks), drawn by viser from the URDF and the joint states over DDS."""
from __future__ import annotations

import socket
import time

import numpy as np
import pytest
from PIL import Image
from scipy import ndimage

from tests.graph.browser import CHROMIUM, Browser
from tests.graph.support import LOGS, NodeProcess, domain

pytestmark = [pytest.mark.dds, pytest.mark.skipif(CHROMIUM is None, reason="no chromium (apt-get install chromium)")]
BACKGROUND = 235      # a channel above this is the page's white (the ground plane)
SOLID = 2             # px: a robot pixel is inside a solid 5 x 5 block, the grid's lines are thinner


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def solid_figure(png) -> tuple[int, int, int]:
    """(pixels, height, width) of the solid non-white blocks between the notice (top left), the
    GUI panel (right) and the axes widget (bottom left); the grid's thin lines are eroded away."""
    rgb = np.asarray(Image.open(png).convert("RGB"), dtype=int)[160:600, 100:640]
    ink = (rgb < BACKGROUND).any(axis=2)
    ys, xs = np.nonzero(ndimage.binary_erosion(ink, structure=np.ones((2 * SOLID + 1, 2 * SOLID + 1))))
    if len(ys) == 0:
        return 0, 0, 0
    return len(ys), int(ys.max() - ys.min()), int(xs.max() - xs.min())


def test_the_page_shows_the_robot_standing(tmp_path):
    d, port = domain("live_page"), free_port()
    with NodeProcess("escher_comms.comms_manager", d, {"scenario": "standing"}), \
            NodeProcess("escher_state.state_estimator", d), \
            NodeProcess("escher_description.robot_state_publisher", d), \
            NodeProcess("escher_bringup.live_view", d, {"port": port}) as view:
        t0 = time.monotonic()
        while f"http://127.0.0.1:{port}" not in view.output():
            assert view.alive() and time.monotonic() - t0 < 180, view.output()
            time.sleep(0.5)
        shots = []
        with Browser(f"http://127.0.0.1:{port}") as browser:
            for i in range(12):   # software WebGL on a shared machine: the first frames take a while
                time.sleep(5)
                shots.append(browser.screenshot(tmp_path / f"view_{i}.png"))
                pixels, height, width = solid_figure(shots[-1])
                if pixels > 3000 and height > 150:
                    break
            errors = browser.console
    (LOGS / "live_view.png").write_bytes(shots[-1].read_bytes())   # for a person to look at
    assert not errors, errors
    # the robot standing, seen from 3.8 m: a solid figure taller than wide (230 x 118 px here; not the links
    # piled at the origin, as before the first joint state: 93 px high, 62 wide)
    assert pixels > 3000 and height > 150 and height > 1.3 * width, (pixels, height, width, shots[-1])

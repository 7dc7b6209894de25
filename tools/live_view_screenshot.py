"""A screenshot of the live view while `escher demo --view` runs (issue 17): the robot with its
right palm on the box, the desired contact forces as arrows, the hand's friction cone, the CoM and
DCM and the support region, as a person sees them in the browser.

    netns-run .venv/bin/python tools/live_view_screenshot.py [-o docs/figures/live_view_demo.png]

Starts the demo with --view on a free port, opens the page in headless Chromium (Debian's
chromium, driven as tests/graph/test_live_view.py drives it) as soon as it is served, and once the
demo says the hand is loaded and the estimate runs ("[demo] estimating"), takes a screenshot every
few seconds of the estimation; the last one taken before the estimate ends is written to the
output (the cone drawn then is the controller's while probing: friction_estimator's probe_friction,
mu 2.0, wide open so that the controller can push past the surface's cone). The demo then finishes
by itself (Ctrl-C after a timeout). Exit status 0 with the figure,
1 without (the reason on stderr).
"""
from __future__ import annotations

import argparse
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from tests.graph.browser import CHROMIUM, Browser  # noqa: E402

LOADED = "[demo] estimating"      # the demo's line once the palm is on the box, loaded to F_N,d
SHOT_EVERY = 4.0                  # s (wall) between screenshots during the estimation
MAX_SHOTS = 6
# viser's notices (its "Software WebGL rendering detected" over the scene): closed before a shot
CLOSE_NOTICES = """(() => { const b = [...document.querySelectorAll('[class*="Notification"] button')];
  b.forEach(x => x.click()); return b.length; })()"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class DemoLines:
    """The demo's stderr, read on a thread: its lines (split at \\n and the progress's \\r)."""

    def __init__(self, stream) -> None:
        self.lines: list[str] = []
        self._thread = threading.Thread(target=self._read, args=(stream,), daemon=True)
        self._thread.start()

    def _read(self, stream) -> None:
        part = ""
        for ch in iter(lambda: stream.read(1), ""):
            if ch in "\r\n":
                if part.strip():
                    self.lines.append(part)
                    print(part, file=sys.stderr, flush=True)
                part = ""
            else:
                part += ch

    def seen(self, text: str) -> bool:
        return any(text in line for line in self.lines)

    def after(self, text: str) -> list[str]:
        """The demo's own lines ([demo] ...) after the first containing `text`."""
        for i, line in enumerate(self.lines):
            if text in line:
                return [x for x in self.lines[i + 1:] if x.startswith("[demo]")]
        return []


def wait_until(condition, timeout: float, proc: subprocess.Popen, what: str) -> None:
    t0 = time.monotonic()
    while not condition():
        if proc.poll() is not None:
            raise RuntimeError(f"the demo exited (status {proc.returncode}) before {what}")
        if time.monotonic() - t0 > timeout:
            raise RuntimeError(f"no {what} within {timeout:.0f} s")
        time.sleep(0.5)


def served(url: str) -> bool:
    try:
        with urllib.request.urlopen(url, timeout=2) as r:
            return r.status == 200
    except OSError:
        return False


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-o", "--output", default=str(ROOT / "docs" / "figures" / "live_view_demo.png"))
    ap.add_argument("--width", type=int, default=1280)
    ap.add_argument("--height", type=int, default=900)
    args = ap.parse_args(argv)
    if CHROMIUM is None:
        print("live_view_screenshot: no chromium (apt-get install chromium, as `make setup` does)", file=sys.stderr)
        return 1
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    work = ROOT / "build" / "live_view_screenshot"
    work.mkdir(parents=True, exist_ok=True)
    demo = subprocess.Popen([sys.executable, "-m", "escher_bringup.cli", "demo", "--view", "--view-port", str(port),
                             "--plot", str(work / "estimate.png")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    lines = DemoLines(demo.stderr)
    shot = None
    try:
        wait_until(lambda: served(url), 300, demo, f"live view at {url}")
        with Browser(url, args.width, args.height) as browser:
            wait_until(lambda: lines.seen(LOADED), 600, demo, f"'{LOADED}' from the demo")
            for i in range(MAX_SHOTS):
                time.sleep(SHOT_EVERY)
                if lines.after(LOADED):          # the estimate has ended: the hand is about to leave
                    break
                closed = browser.call("Runtime.evaluate", expression=CLOSE_NOTICES, returnByValue=True)
                if i == 0:
                    print(f"live_view_screenshot: closed {closed['result'].get('value')} notice(s)", file=sys.stderr)
                time.sleep(1.0)
                shot = browser.screenshot(work / f"shot_{i}.png")
                print(f"live_view_screenshot: {shot}", file=sys.stderr, flush=True)
            errors = browser.console
        if errors:
            print(f"live_view_screenshot: the page's console errors: {errors}", file=sys.stderr)
    except RuntimeError as err:
        print(f"live_view_screenshot: {err}", file=sys.stderr)
    finally:
        try:
            demo.wait(900)      # a loaded machine runs the demo 10-20 times slower than real time
        except subprocess.TimeoutExpired:
            demo.send_signal(signal.SIGINT)
            demo.wait(60)
    if shot is None:
        print("live_view_screenshot: no screenshot taken during the estimation", file=sys.stderr)
        return 1
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(shot, args.output)
    print(f"wrote {args.output} (demo exit status {demo.returncode})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

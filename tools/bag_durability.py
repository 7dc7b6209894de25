"""Measure durable recording: all topics of the demo at 1 kHz for a minute lose nothing, the
recorder's memory stays bounded, and a recorder killed with SIGKILL leaves a readable bag.

    netns-run .venv/bin/python tools/bag_durability.py [--seconds 60] [--kill-after 30] \
        [--ground-truth-rate 100] [--comms-manager] [--domain 77] [--work DIR] [--json]

Real processes over real DDS, two runs:
1. complete: `bag_recorder` with its default topics (every topic of the demo), sim time and header
   log time, as `escher launch --record` starts it, and the demo's publishers: tools/bag_load.py
   `sensors` (the comms manager's topics: five sensors at 1 kHz, ground truth at
   --ground-truth-rate, /clock) and `others` (effort commands and controller status at 1 kHz,
   estimator progress and result, latched motion state), for --seconds of wall time. With
   --comms-manager the real comms manager (real time, joint hold) publishes the sensors instead
   (on a loaded machine it runs below 1 kHz), and is stopped with SIGINT before the recorder.
   Per topic (count_topics): published, recorded, missing; DDS-reported losses; the recorder's RSS
   every 0.25 s (/proc/PID/status) while recording and every 0.05 s while closing; its CPU.
2. kill: the same graph; the recorder is sent SIGKILL --kill-after s (wall time) after the first
   sensor tick (with --comms-manager: after it started recording /joint_states). The file is read back with BagReader(recover=True) (what
   `escher bag info` and `escher bag estimate` do): seconds and messages recovered, and whether
   the recovered /joint_states ticks are contiguous from the first; and `escher bag info`'s line.
Prints one JSON object (indented without --json); tests/graph/test_bag_durability.py runs a short version.
"""
from __future__ import annotations

import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_lockstep import cpu_seconds  # noqa: E402

from escher_core import topics  # noqa: E402

STAND_IN_RATE = 1000.0   # Hz: effort commands and controller status
PROGRESS_EVERY = 20      # stand-in messages per estimator progress message (50 Hz)


def ros_env(domain: int) -> dict:
    return dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
                PYTHONUNBUFFERED="1")


def start(cmd: list[str], domain: int, log: Path) -> subprocess.Popen:
    return subprocess.Popen(cmd, env=ros_env(domain), stdout=open(log, "w"),
                            stderr=subprocess.STDOUT, start_new_session=True)


def node(module: str, params: dict) -> list[str]:
    args = [sys.executable, "-m", module, "--ros-args"]
    for key, value in params.items():
        args += ["-p", f"{key}:={value}"]
    return args


def rss_kb(pid: int) -> tuple[int, int] | None:
    """(VmRSS, VmHWM) of a process in kB, or None once it is gone."""
    try:
        text = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return None
    fields = dict(line.split(":", 1) for line in text.splitlines() if ":" in line)
    try:
        return int(fields["VmRSS"].split()[0]), int(fields["VmHWM"].split()[0])
    except (KeyError, ValueError):
        return None


def wait_for(log: Path, text: str, proc: subprocess.Popen, timeout: float = 60.0) -> float:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if log.exists() and text in log.read_text():
            return time.monotonic()
        if proc.poll() is not None:
            raise RuntimeError(f"{proc.args[2]} exited ({proc.returncode}):\n{log.read_text()}")
        time.sleep(0.02)
    raise RuntimeError(f"no {text!r} within {timeout} s:\n{log.read_text()}")


def stop(proc: subprocess.Popen, sig=signal.SIGINT, timeout: float = 60.0) -> int:
    if proc.poll() is None:
        proc.send_signal(sig)
    try:
        return proc.wait(timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        return proc.wait()


class Graph:
    """Recorder and publisher processes of one run."""

    def __init__(self, work: Path, domain: int, seconds: float, gt_rate: float,
                 comms_manager: bool) -> None:
        """seconds: how long the stand-ins publish (a comms manager runs until stopped)."""
        self.work, self.domain, self.bag = work, domain, work / "bag"
        self.logs = {name: work / f"{name}.log" for name in ("recorder", "sensors", "others")}
        self.recorder = start(node("escher_bringup.bag_recorder", {
            "output": self.bag, "use_sim_time": "true", "log_time": "header"}),
            domain, self.logs["recorder"])
        load = [sys.executable, str(Path(__file__).with_name("bag_load.py"))]
        if comms_manager:
            self.sensors = start(node("escher_comms.comms_manager", {
                "lockstep": "false", "joint_hold": "true", "ground_truth_rate": gt_rate}),
                domain, self.logs["sensors"])
        else:
            self.sensors = start(load + ["sensors", str(seconds), "--ground-truth-rate",
                                         str(gt_rate)], domain, self.logs["sensors"])
        self.others = start(load + ["others", str(seconds)], domain, self.logs["others"])
        self.comms_manager = comms_manager
        self.procs = [self.others, self.sensors, self.recorder]
        self.recording_since = wait_for(self.logs["recorder"],
                                        f"recording {topics.absolute(topics.JOINT_STATES)}",
                                        self.recorder)
        # the sensors' first tick (a stand-in waits until the recorder subscribed to all it sends)
        self.sensors_since = self.recording_since if comms_manager else \
            wait_for(self.logs["sensors"], "publishing", self.sensors)

    def load_done(self) -> bool:
        """The stand-ins have published, been acknowledged and exited."""
        return self.others.poll() is not None and (self.comms_manager or
                                                   self.sensors.poll() is not None)

    def published(self) -> dict:
        """{topic: count} the stand-ins published."""
        out = {}
        for name in ("sensors", "others") if not self.comms_manager else ("others",):
            report = json.loads(self.logs[name].read_text().strip().splitlines()[-1])
            out.update(report["published"])
            out.setdefault("_wall_s", {})[name] = report["seconds"]
        return out

    def sample_rss(self, until, period: float = 0.25) -> list[tuple[float, int, int]]:
        """(s since recording started, VmRSS kB, VmHWM kB) of the recorder until until() is true
        or the recorder is gone."""
        samples = []
        while not until():
            got = rss_kb(self.recorder.pid)
            if got is None:
                break
            samples.append((time.monotonic() - self.recording_since, *got))
            time.sleep(period)
        return samples

    def kill_all(self) -> None:
        for p in self.procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()


def complete_run(work: Path, domain: int, seconds: float, gt_rate: float,
                 comms_manager: bool) -> dict:
    """Record while the stand-ins publish for `seconds`; then stop a comms manager and the
    recorder with SIGINT, the recorder last (as escher launch does)."""
    g = Graph(work, domain, seconds, gt_rate, comms_manager)
    try:
        t0, cpu0 = time.monotonic(), cpu_seconds(g.recorder.pid)
        samples = g.sample_rss(g.load_done)
        wall = time.monotonic() - t0
        cpu = (cpu_seconds(g.recorder.pid) - cpu0) / wall
        published = g.published()
        if comms_manager:
            stop(g.sensors)
        g.recorder.send_signal(signal.SIGINT)
        closing = g.sample_rss(lambda: g.recorder.poll() is not None, period=0.05)
        rc = stop(g.recorder)
    finally:
        g.kill_all()
    publish_wall = published.pop("_wall_s")
    return {"recorder_exit": rc, "wall_s": wall, "publish_wall_s": publish_wall,
            "recorder_cpu": cpu, "rss": rss_summary(samples, closing),
            **count_topics(g.bag, gt_rate, published)}


def rss_summary(samples, closing) -> dict:
    """Recorder memory (MB): after 5 s, at the end of recording, max while recording, max while
    closing, VmHWM (peak) at the last sample."""
    mb = 1 / 1024
    warm = [s for s in samples if s[0] >= 5.0] or samples
    every = samples + closing
    return {"after_5s_mb": warm[0][1] * mb, "end_mb": samples[-1][1] * mb,
            "max_recording_mb": max(s[1] for s in samples) * mb,
            "max_closing_mb": max((s[1] for s in closing), default=0) * mb,
            "peak_hwm_mb": max(s[2] for s in every) * mb,
            "growth_after_5s_mb": (max(s[1] for s in warm) - warm[0][1]) * mb,
            "samples": len(every)}


def count_topics(bag: Path, gt_rate: float, published: dict) -> dict:
    """Published, recorded and missing messages per topic of the bag. A stand-in's topics: its
    count (it waits until the recorder acknowledged every message). A real comms manager's
    stamped topics: every tick (or ground-truth period) from the first recorded to the last must
    be there (it is stopped with SIGINT while publishing, so its stream has no defined end); its
    topics without a header (log time = receipt) are checked by DDS's loss reports only."""
    from escher_core.bag import BagReader
    periods = {topics.absolute(t): 1_000_000 for t in topics.SENSORS}
    ground_truth = topics.absolute(topics.GROUND_TRUTH) + "/"
    with BagReader(bag) as reader:
        info = reader.verify()
        stamped = {t: reader.typestore.fielddefs[i.msgtype][1][:1] for t, i in info.topics.items()}
        stamps: dict[str, list[int]] = {t: [] for t in info.topics}
        for topic, t, _ in reader.messages(raw=True):
            stamps[topic].append(t)
    lost = json.loads(reader_custom(bag).get("escher.lost_messages", "{}"))
    rows = {}
    for topic, ts in sorted(stamps.items()):
        has_header = bool(stamped[topic]) and stamped[topic][0][0] == "header"
        if topic in published:
            check, sent = "count", published[topic]
            missing = sent - len(ts)
        elif (topic in periods or topic.startswith(ground_truth)) and has_header and ts:
            period = periods.get(topic, round(1e9 / gt_rate))
            check, sent = "stamps", (max(ts) - min(ts)) // period + 1
            missing = sent - len(set(ts))
        else:
            check, sent, missing = "dds", len(ts) + lost.get(topic, 0), lost.get(topic, 0)
        rows[topic] = {"check": check, "published": sent, "recorded": len(ts), "missing": missing}
    return {"topics": rows, "messages": info.message_count, "bag_seconds": info.duration,
            "missing_total": sum(r["missing"] for r in rows.values()),
            "dds_lost_total": sum(lost.values()), "bag_bytes": reader_size(bag)}


def reader_custom(bag: Path) -> dict:
    import yaml
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    return meta.get("custom_data") or {}


def reader_size(bag: Path) -> int:
    return sum(f.stat().st_size for f in bag.glob("*.mcap"))


def kill_run(work: Path, domain: int, kill_after: float, gt_rate: float,
             comms_manager: bool) -> dict:
    from escher_core.bag import BagReader
    g = Graph(work, domain, kill_after + 30.0, gt_rate, comms_manager)
    try:
        samples = g.sample_rss(lambda: time.monotonic() - g.sensors_since >= kill_after)
        os.kill(g.recorder.pid, signal.SIGKILL)
        killed_after = time.monotonic() - g.sensors_since
        g.recorder.wait()
    finally:
        g.kill_all()
    joint = topics.absolute(topics.JOINT_STATES)
    with BagReader(g.bag, recover=True) as reader:
        cut = reader.truncation
        ticks = [t for _, t, _ in reader.messages([joint], raw=True)]
    info = subprocess.run([sys.executable, "-m", "escher_bringup.cli", "bag", "info", str(g.bag)],
                          capture_output=True, text=True, timeout=600)
    contiguous = ticks == list(range(ticks[0], ticks[0] + 1_000_000 * len(ticks), 1_000_000)) \
        if ticks else False
    return {"killed_after_s": killed_after, "truncated": cut.as_dict() if cut else None,
            "joint_states_recovered": len(ticks),
            "joint_states_seconds": (ticks[-1] - ticks[0]) * 1e-9 if ticks else 0.0,
            "joint_states_contiguous": contiguous,
            "rss_max_mb": max(s[1] for s in samples) / 1024,
            "bag_info_exit": info.returncode, "bag_info_stderr": info.stderr.strip()}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="length of the complete run (s)")
    ap.add_argument("--kill-after", type=float, default=30.0,
                    help="s of recording before the SIGKILL (0: no kill run)")
    ap.add_argument("--ground-truth-rate", type=float, default=100.0,
                    help="Hz (the demo: 100; 1000 puts every topic at 1 kHz)")
    ap.add_argument("--comms-manager", action="store_true",
                    help="the real comms manager (real time) instead of the sensors stand-in")
    ap.add_argument("--domain", type=int, default=77)
    ap.add_argument("--work", type=Path, help="keep the bags and logs in this new folder")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="bag_durability_") as tmp:
        work = args.work or Path(tmp)
        work.mkdir(exist_ok=args.work is None)
        (work / "complete").mkdir()
        out = {"seconds": args.seconds, "ground_truth_rate": args.ground_truth_rate,
               "complete": complete_run(work / "complete", args.domain, args.seconds,
                                        args.ground_truth_rate, args.comms_manager)}
        if args.kill_after > 0:
            (work / "kill").mkdir()
            out["kill"] = kill_run(work / "kill", args.domain + 1, args.kill_after,
                                   args.ground_truth_rate, args.comms_manager)
    if args.json:
        print(json.dumps(out))
    else:
        print(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())

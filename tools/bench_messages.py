#!/usr/bin/env python3
"""CPU cost of the graph's 1 kHz messages, and of two cheaper ways to move them (a lever study).

    netns-run .venv/bin/python tools/bench_messages.py [--count 3000]

For each message the comms manager and the controller write every tick (JointState with the 38
names, Odometry, WrenchStamped, Imu, the controller's effort command and ControllerStatus) it
measures, in CPU microseconds per message (time.thread_time, medians of 5 rounds):
- publish: fill the message object as the nodes do, then rclpy publish (a subscriber process
  is matched, so DDS really writes);
- publish_bytes: patch a pre-serialized CDR template in place (stamp and the float64 fields,
  at offsets found once by serializing sentinel values) and publish the bytes;
- take: take + deserialize in the subscriber; take_raw: take the serialized bytes only;
  take_raw_parse: raw take + numpy views on the float64 fields at the template's offsets.
The template is exact: a patched template deserializes to the filled message (checked here;
the bytes themselves differ in CDR padding, which serialize_message leaves uninitialised).
"""
from __future__ import annotations

import argparse
import array
import os
import statistics
import struct
import subprocess
import sys
import time

import numpy as np
import rclpy
from builtin_interfaces.msg import Time
from escher_interfaces.msg import ControllerStatus
from geometry_msgs.msg import Wrench, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import Imu, JointState

from escher_core.model.names import CONTACT_FRAMES
from escher_core.model.robot_model import RobotModel

QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=1000)
SENTINEL_SEC, SENTINEL_NSEC = 0x5A5A5A5A, 0x3C3C3C3C


class CdrTemplate:
    """A message's CDR bytes with the stamp and chosen float64 runs at known offsets."""

    def __init__(self, msg, runs: dict[str, int], set_run):
        """runs: name -> number of float64; set_run(msg, name, values) writes them into msg."""
        self.runs = {}
        probe = {}
        base = 1.2345e-300
        for i, (name, n) in enumerate(runs.items()):
            probe[name] = base * (i + 2) * (1.0 + np.arange(n) * 1e-3)
            set_run(msg, name, probe[name])
        msg.header.stamp = Time(sec=SENTINEL_SEC, nanosec=SENTINEL_NSEC)
        self.buf = bytearray(serialize_message(msg))
        self.stamp = self.buf.find(struct.pack("<iI", SENTINEL_SEC, SENTINEL_NSEC))
        if self.stamp < 0:
            raise ValueError("stamp not found in the serialized template")
        for name, values in probe.items():
            off = self.buf.find(values.astype("<f8").tobytes())
            if off < 0:
                raise ValueError(f"field run {name} is not contiguous in the serialized message")
            self.runs[name] = (off, values.size)
        self.view = {name: np.frombuffer(self.buf, dtype="<f8", count=n, offset=off)
                     for name, (off, n) in self.runs.items()}

    def fill(self, sec: int, nanosec: int, **values) -> bytes:
        struct.pack_into("<iI", self.buf, self.stamp, sec, nanosec)
        for name, v in values.items():
            self.view[name][:] = v
        return bytes(self.buf)

    def parse(self, data: bytes, name: str) -> np.ndarray:
        off, n = self.runs[name]
        return np.frombuffer(data, dtype="<f8", count=n, offset=off)


def float_array(v) -> array.array:
    a = array.array("d")
    a.frombytes(np.ascontiguousarray(v, dtype=float).tobytes())
    return a


def cases(names: list[str]):
    """(topic, type, make message, fill it as the node does (msg, k), template runs, setter)."""
    nj = len(names)
    rng = np.random.default_rng(0)
    q, v, tau = rng.normal(size=nj), rng.normal(size=nj), rng.normal(size=nj)
    vec = rng.normal(size=13)

    def set_js(m, name, x):
        setattr(m, name, float_array(x))

    def fill_js(m, k):
        m.header.stamp = Time(sec=k, nanosec=0)
        m.position, m.velocity, m.effort = float_array(q), float_array(v), float_array(tau)

    def fill_cmd(m, k):
        m.header.stamp = Time(sec=k, nanosec=0)
        m.name = names
        m.effort = tau.tolist()

    def set_odom(m, name, x):
        if name == "pose":
            p, o = m.pose.pose.position, m.pose.pose.orientation
            p.x, p.y, p.z, o.x, o.y, o.z, o.w = (float(a) for a in x[:7])
        else:
            tl, ta = m.twist.twist.linear, m.twist.twist.angular
            tl.x, tl.y, tl.z, ta.x, ta.y, ta.z = (float(a) for a in x[:6])

    def fill_odom(m, k):
        m.header.stamp = Time(sec=k, nanosec=0)
        set_odom(m, "pose", vec[:7])
        set_odom(m, "twist", vec[7:13])

    def set_wrench(m, name, x):
        f, t = m.wrench.force, m.wrench.torque
        f.x, f.y, f.z, t.x, t.y, t.z = (float(a) for a in x[:6])

    def fill_wrench(m, k):
        m.header.stamp = Time(sec=k, nanosec=0)
        set_wrench(m, "wrench", vec)

    def set_imu(m, name, x):
        if name == "orientation":
            o = m.orientation
            o.x, o.y, o.z, o.w = (float(a) for a in x[:4])
        else:
            t = getattr(m, name)
            t.x, t.y, t.z = (float(b) for b in x[:3])

    def fill_imu(m, k):
        m.header.stamp = Time(sec=k, nanosec=0)
        set_imu(m, "orientation", vec[:4])
        set_imu(m, "angular_velocity", vec[4:7])
        set_imu(m, "linear_acceleration", vec[7:10])

    contacts = list(CONTACT_FRAMES)[:3]

    def make_status():
        s = ControllerStatus()
        s.contacts = contacts
        s.desired_wrenches = [Wrench() for _ in contacts]
        s.friction = [0.5] * len(contacts)
        return s

    def fill_status(s, k):
        s.header.stamp = Time(sec=k, nanosec=0)
        s.header.frame_id = "world"
        s.active, s.fallback, s.qp_status, s.message = True, False, "solved", "ok"
        s.solve_time, s.max_constraint_violation = 1e-3, 1e-6
        s.contacts = contacts
        s.desired_wrenches = []
        for _ in contacts:
            w = Wrench()
            w.force.x, w.force.y, w.force.z = (float(x) for x in vec[:3])
            w.torque.x, w.torque.y, w.torque.z = (float(x) for x in vec[3:6])
            s.desired_wrenches.append(w)
        s.friction = [0.5] * len(contacts)
        s.com.x, s.com.y, s.com.z = (float(x) for x in vec[:3])
        s.dcm.x, s.dcm.y, s.dcm.z = (float(x) for x in vec[3:6])

    def set_status(s, name, x):
        for i, w in enumerate(s.desired_wrenches):
            w.force.x, w.force.y, w.force.z = (float(a) for a in x[6 * i:6 * i + 3])
            w.torque.x, w.torque.y, w.torque.z = (float(a) for a in x[6 * i + 3:6 * i + 6])

    return [
        ("/bm/joint_states", JointState, lambda: JointState(name=names), fill_js,
         {"position": nj, "velocity": nj, "effort": nj}, set_js, {"position": q, "velocity": v, "effort": tau}),
        ("/bm/odom", Odometry, lambda: Odometry(child_frame_id="pelvis"), fill_odom, {"pose": 7, "twist": 6},
         set_odom, {"pose": vec[:7], "twist": vec[7:13]}),
        ("/bm/wrench", WrenchStamped, WrenchStamped, fill_wrench, {"wrench": 6}, set_wrench, {"wrench": vec[:6]}),
        ("/bm/imu", Imu, Imu, fill_imu, {"orientation": 4, "angular_velocity": 3, "linear_acceleration": 3},
         set_imu, {"orientation": vec[:4], "angular_velocity": vec[4:7], "linear_acceleration": vec[7:10]}),
        ("/bm/effort_command", JointState, lambda: JointState(name=names), fill_cmd, {"effort": nj}, set_js,
         {"effort": tau}),
        ("/bm/status", ControllerStatus, make_status, fill_status, {"wrenches": 6 * len(contacts)}, set_status,
         None),
    ]


def subscriber(seconds: float) -> int:
    """The matched subscriber: takes every message (deserialized and raw in turn) and prints its costs."""
    from escher_ros.intake import ReadyWaiter, TakenByCaller, take
    rclpy.init()
    node = rclpy.create_node("bench_messages_sub")
    names = RobotModel().joint_names
    group = TakenByCaller()
    subs, templates = {}, {}
    for topic, mtype, make, _fill, runs, setter, _vals in cases(names):
        subs[topic] = node.create_subscription(mtype, topic, lambda _m: None, QOS, callback_group=group)
        templates[topic] = CdrTemplate(make(), runs, setter)
    waiter = ReadyWaiter(node, subscriptions=list(subs.values()))
    costs = {t: {"take": [], "take_raw": [], "take_raw_parse": []} for t in subs}
    k, end = 0, time.monotonic() + seconds
    while time.monotonic() < end:
        if not waiter.wait(0.1):
            continue
        for topic, sub in subs.items():
            while True:
                mode = ("take", "take_raw", "take_raw_parse")[k % 3]
                t0 = time.thread_time()
                msg = take(sub, raw=mode != "take")
                if msg is not None and mode == "take_raw_parse":
                    tmpl = templates[topic]
                    for name in tmpl.runs:
                        tmpl.parse(msg, name).copy()
                dt = time.thread_time() - t0
                if msg is None:
                    break
                costs[topic][mode].append(dt)
                k += 1
    for topic, c in costs.items():
        print("SUB " + topic + " " + " ".join(f"{m}={statistics.median(v) * 1e6:.1f}" if v else f"{m}=nan"
                                              for m, v in c.items()), flush=True)
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=3000, help="messages per type and round (default 3000)")
    ap.add_argument("--subscriber", type=float, default=0.0, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.subscriber:
        return subscriber(args.subscriber)
    rclpy.init()
    node = rclpy.create_node("bench_messages_pub")
    names = RobotModel().joint_names
    rows = cases(names)
    pubs = {topic: node.create_publisher(mtype, topic, QOS) for topic, mtype, *_ in rows}
    sub = subprocess.Popen([sys.executable, __file__, "--subscriber", str(20 + args.count * len(rows) * 1e-3)],
                           stdout=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while any(p.get_subscription_count() == 0 for p in pubs.values()) and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)
    res = {topic: {"publish": [], "publish_bytes": []} for topic in pubs}
    for rnd in range(5):
        for topic, mtype, make, fill, runs, setter, vals in rows:
            pub, msg = pubs[topic], make()
            tmpl = CdrTemplate(make(), runs, setter)
            fill(msg, 1)
            if vals is not None:       # the template, filled, deserializes to the filled message
                if deserialize_message(tmpl.fill(1, 0, **vals), mtype) != msg:
                    raise AssertionError(f"template of {topic} does not give the filled message")
            for mode in ("publish", "publish_bytes"):
                t0 = time.thread_time()
                for k in range(args.count):
                    if mode == "publish":
                        fill(msg, k)
                        pub.publish(msg)
                    else:
                        pub.publish(tmpl.fill(k, 0, **{n: vals[n] if vals else tmpl.view[n] for n in tmpl.runs}))
                res[topic][mode].append((time.thread_time() - t0) / args.count)
            time.sleep(0.2)
    out, _ = sub.communicate(timeout=120)
    take_costs = {}
    for line in out.splitlines():
        if line.startswith("SUB "):
            _, topic, *kv = line.split()
            take_costs[topic] = dict(x.split("=") for x in kv)
    print(f"CPU us per message (medians of 5 rounds of {args.count}; take costs in the subscriber process):")
    print(f"{'topic':22s} {'publish':>8s} {'pub bytes':>9s} {'take':>7s} {'raw':>7s} {'raw+parse':>9s}")
    for topic in pubs:
        p = {m: statistics.median(v) * 1e6 for m, v in res[topic].items()}
        t = take_costs.get(topic, {})
        print(f"{topic:22s} {p['publish']:8.1f} {p['publish_bytes']:9.1f} {t.get('take', 'nan'):>7s} "
              f"{t.get('take_raw', 'nan'):>7s} {t.get('take_raw_parse', 'nan'):>9s}")
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == "__main__":
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    sys.exit(main())

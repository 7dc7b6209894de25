"""`escher demo`: the whole story headless (thesis 5.4).

Launch the graph, Stand Prep -> Stand -> Stand Manipulate, the right palm to the box top,
Multi-Contact loaded to F_N,d, estimate mu_s (Algorithm 1 from the ankle sensors), widen the
controller's friction cone with it, leave the contact, stop. Prints one JSON object with --json;
support_area_before_m2 / _after_m2: the static-equilibrium region of the stance after the estimate
at the hand's mu before and after it (only mu differs: `support_areas`), beside the regions the
motion manager published before the estimate and after it.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

from escher_bringup.commands import output
from escher_bringup.commands.estimate import (add_estimate_arguments, estimate_request, method_fields,
                                              print_progress)
from escher_bringup.commands.launch import add_sensor_arguments, graph_nodes
from escher_bringup.commands.view import add_view_arguments
from escher_bringup.commands.validate import finite_nonnegative, finite_positive
from escher_core import messages, paths, topics
from escher_core.friction.plot import plot_run, record_of
from escher_core.model import names

BOX_HAND = names.hand("right")   # the palm of the HAND_ON_BOX posture (config/scenario_box.yaml)


def say(text: str) -> None:
    print(f"[demo] {text}", file=sys.stderr, flush=True)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="headless: stand, hand on the box, estimate friction, widen the cone")
    p.add_argument("--mu-s", type=finite_positive("--mu-s"), default=0.5, help="box static friction (default 0.5)")
    p.add_argument("--mu-k", type=finite_positive("--mu-k"), default=0.4, help="box kinetic friction (default 0.4)")
    add_estimate_arguments(p)
    p.add_argument("--walk-in", type=finite_nonnegative("--walk-in"), default=0.0, metavar="D",
                   help="m: start D m further back from the box and walk to the standing spot first")
    add_sensor_arguments(p)
    p.add_argument("--record", metavar="PATH", help="record the run to this MCAP bag")
    p.add_argument("--plot", metavar="PNG", default=str(paths.work_dir("demo") / "estimate.png"),
                   help="plot of F_T, F_N and mu over time (default build/demo/estimate.png)")
    add_view_arguments(p)
    p.set_defaults(func=run)


def support_areas(client, hand: str, normal_force: float, mu_before: float, mu_after: float,
                  published_before: float | None) -> dict:
    """The static-equilibrium region (m^2) of the robot's stance now (both feet, `hand` loaded to
    normal_force) at the hand's mu before and after the estimate: the motion manager's own code
    (escher_core.motion.region) on the state the nodes see, so that only mu differs; beside it the
    regions the motion manager published before the estimate and now (the hand slid in between)."""
    from escher_core.motion.kinematics import MotionKinematics
    from escher_core.motion.region import SupportTracker, controller_parameter_names
    from escher_core.support.body import SupportBody

    kinematics = MotionKinematics()
    frames = kinematics.inputs(*client.robot_state(messages.JointOrder(kinematics.joint_names))).contact_frames
    controller = {n: client.get_parameter(topics.MOMENTUM_CONTROLLER, n) for n in controller_parameter_names()}
    tracker = SupportTracker(SupportBody.from_model(kinematics.model), controller=controller)
    support = {**{f: (None, None) for f in names.FEET}, hand: (float(normal_force), None)}
    areas = {}
    for t, key, mu in ((0.0, "support_area_before_m2", mu_before), (1.0, "support_area_after_m2", mu_after)):
        tracker.set_controller_parameter(f"friction.{hand}", mu)
        tracker.update(t, support, frames)
        areas[key] = tracker.region.area_m2 if tracker.region is not None else None
    areas["support_area_published_before_m2"] = published_before
    areas["support_area_published_after_m2"] = client.support_area()
    return areas


def run(args: argparse.Namespace) -> int:
    if args.mu_k > args.mu_s:
        return output.error(args, "demo", "--mu-k must not exceed --mu-s", 2)
    if args.hand != BOX_HAND:
        return output.error(args, "demo", f"the box scene puts {BOX_HAND} on the box; accepted --hand: {BOX_HAND}", 2)
    from escher_bringup.client import GraphClient, GraphError
    from escher_bringup.graph import Graph

    wall0 = time.monotonic()
    nodes = graph_nodes("box", args.record, mu_s=args.mu_s, mu_k=args.mu_k, sensors=args.sensors, seed=args.seed,
                        robot_x_offset=-args.walk_in, view_port=args.view_port if args.view else None)
    walk = None
    with Graph(nodes) as graph, GraphClient("escher_demo") as client:
        try:
            say(f"starting {', '.join(spec.name for spec in nodes)}")
            if not client.spin_until(lambda: client.motion_state is not None or graph.dead(), 120):
                raise GraphError(f"no {topics.MOTION_STATE} within 120 s")
            if graph.dead():
                raise GraphError(f"{graph.dead()} exited: see build/logs/")
            if args.walk_in > 0:
                walk = walk_in(client, graph, args.walk_in)
            hand, friction = BOX_HAND, f"friction.{BOX_HAND}"
            client.load_hand_on_box(args.normal_force, say, hand)
            mu_before = client.get_parameter(topics.MOMENTUM_CONTROLLER, friction)
            published_before = client.support_area()
            say(f"estimating (controller {friction} = {mu_before})")
            response = client.estimate(estimate_request(args), on_progress=print_progress)
            print(file=sys.stderr)
            say(response.message)
            mu_after = client.get_parameter(topics.MOMENTUM_CONTROLLER, friction)
            client.wait_sim(0.5)       # the motion manager's region follows the new mu at its next check
            areas = support_areas(client, hand, args.normal_force, mu_before, mu_after, published_before)
            say(f"support region: {areas['support_area_before_m2']:.4f} m^2 at mu {mu_before} -> "
                f"{areas['support_area_after_m2']:.4f} m^2 at mu {mu_after:.4f} (published: "
                f"{areas['support_area_published_before_m2']} -> {areas['support_area_published_after_m2']})")
            records = [record_of(m) for m in client.progress]
            if records and args.plot:
                t0 = client.progress[0].start_time
                axis = names.TANGENTIAL_AXES[args.direction]
                truth = [(t - t0, axis[0] * fx + axis[1] * fy, fz) for t, fx, fy, fz in client.true_hand
                         if t0 <= t <= t0 + records[-1]["elapsed"]]
                plot_run(records, args.plot, mu_s_true=args.mu_s, truth=truth,
                         title=f"ESCHER friction estimate: F_N,d {args.normal_force} N, "
                         + (f"fast, ramp {client.progress[0].ramp_rate:g} N/s" if args.method == "fast"
                            else f"k {args.step} N" + (f", fine step {args.fine_step} N" if args.fine_step else "")))
                say(f"plot: {args.plot}")
            client.set_contact(hand, False)
            client.wait_sim(1.5)
            fell = client.motion_state is not None and client.motion_state.behavior == "fall"
        except GraphError as err:
            return output.error(args, "demo", str(err))
    mu = float(response.mu_s)
    out = {
        "success": bool(response.success), "mu_s_estimate": mu, "mu_s_true": args.mu_s, "mu_k_true": args.mu_k,
        "error_percent": 100.0 * (mu - args.mu_s) / args.mu_s if math.isfinite(mu) else math.nan,
        "f_t_max": float(response.f_t_max), "f_n_at_max": float(response.f_n_at_max),
        "duration_s": float(response.duration), "controller_mu_before": mu_before,
        "controller_mu_after": mu_after, **areas, "normal_force": args.normal_force, "step": args.step,
        "fine_step": args.fine_step, **method_fields(response),
        "fell": fell, "wall_time_s": time.monotonic() - wall0, "message": response.message,
        "plot": args.plot, "bag": args.record,
    }
    if walk is not None:
        out["walk_in"] = walk
    if args.json:
        print(output.dumps(out))
    else:
        for key, value in out.items():
            print(f"{key:22s} {value}")
    return 0 if response.success and not fell and (walk is None or walk["success"]) else 1


def walk_in(client, graph, distance: float) -> dict:
    """Walk `distance` m forward to the standing spot behind the box (the robot started that far
    back), then stand: its walk report (ground truth, for this report only)."""
    from escher_bringup.client import GraphError
    from escher_bringup.walk_session import WalkSession

    session = WalkSession(client, graph)
    try:
        session.stand()
        say(f"walking {distance:.2f} m to the box")
        report = session.walk_to(distance, 0.0, 0.0, settle=1.0)
    finally:
        session.close()
    say(f"walked {report['distance_m']:.3f} m in {report['duration_s']:.2f} s, pelvis "
        f"{report['final_position_error_m'] * 1000:.1f} mm from the spot")
    if not report["success"]:
        raise GraphError(f"the walk to the box failed: {report}")
    return report


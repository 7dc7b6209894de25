"""escher's controller tick against TSID's on the same robot and the same states
(`tools/bench_controller.py --compare-tsid`).

The problem, built on robot_description/escher.urdf for both (the hand-on-box scene of
bench_scene.py: two feet and the right palm in contact, 15 N normal-force setpoint on the palm):

| | escher (escher_core/control) | TSID 1.10 (tools/tsid_worker.py) |
| --- | --- | --- |
| variables | qdd_j (38) + the 6-D wrench of each contact (18): 56; the base qdd (6) eliminated through the base dynamics | qdd (44) + a 3-D force per corner point, 12 per contact (80) |
| friction | the INNER pyramids of the 4 corners as the 16 faces of the contact wrench cone (rows), inscribed in the cone | 4 rows per point of the OUTER pyramid, |f_t,x|, |f_t,y| <= mu f_n (16 per contact) |
| force limit | f_z <= w_c F_max / sqrt(1 + mu^2), i.e. sum(rho) <= w_c F_max (a bound) | F_min <= sum f_n <= F_max (1 row per contact) |
| contact motion | cost: weight 1000 on J qdd + Jdot v + kd J v = 0 | hard equality, 6 rows per contact (TSID's rigid contact) |
| base dynamics | eliminated (qdd_b = E z + e, exact) | 6 equality rows |
| torque limits | 38 rows on M_j qdd + h_j - J_j^T w | 38 rows (TaskActuationBounds), same quantity |
| joint limits | bounds on qdd_j: q + T qdot + T^2/2 qdd within limits (T 0.1 s), qdd clipped at 1000 | TaskJointPosVelAccBounds: position + acceleration bounds (38 bound pairs) |
| CoM | DCM / VRP linear-momentum task (weight 10) | CoM PD task, the DCM law's gains (Kp = omega k_xi, Kd = omega + k_xi), weight 10 |
| angular momentum | damping task, weight 0.1 on kdot/m | TaskAMEquality, damping, weight 0.1/m^2 (same cost) |
| pelvis | orientation PD, weight 10 | TaskSE3Equality masked to orientation, weight 10 |
| posture | joint PD, weight 1 (arms, torso, head), 1e-4 (legs and the arm in contact) | two TaskJointPosture with masks, weights 1 and 1e-4 |
| hand force | palm wrench setpoint, weights 1 (force) 0.01 (moment) | the contact's force reference, weights 1 and 0.01 |
| solver | DAQP 0.11 (dense dual active set), cold every tick | eiquadprog (dense Goldfarb-Idnani active set), SolverHQuadProgFast |

Both ticks include the model update (Pinocchio), every task, the QP build and the solve; both
run on one thread (OMP_NUM_THREADS=1 for TSID, whose local build links OpenMP). Both
sides run in one process pair, in alternating blocks over the same closed-loop states: escher
controls the PyBullet robot for a block, then escher solves the block's states again in a tight
loop (timed; the torques must be the same bits as in the closed loop), then TSID solves each
state of that block (timed), then the next block. (The closed-loop ticks are reported too: there
each tick follows a PyBullet step in the same process, whose cache footprint slows it.) Each tick is timed in wall time (perf_counter: the
medians and p99 the issue asks for) and in CPU time of the ticking thread (thread_time: on a
machine loaded by others the longer Python tick is preempted more often, so the wall ratio
there grows; the CPU ratio stays put).
"""
from __future__ import annotations

import os
import pickle
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from escher_core import paths
from escher_core.control.tasks import TaskContext
from escher_core.model.names import BASE_FRAME, CONTACT_FRAMES, FEET

TOOLS = Path(__file__).resolve().parent
TSID_VENV = paths.repo_root() / "build" / "tsid-venv"


def tsid_python() -> Path:
    """build/tsid-venv's interpreter, building the environment first if it is missing."""
    if not (TSID_VENV / ".ok").is_file():
        print("building build/tsid-venv (TSID against pin 4.0.0, 4-9 min; once)", file=sys.stderr)
        subprocess.run(["bash", str(TOOLS / "tsid_venv.sh"), str(TSID_VENV)], check=True,
                       stdout=sys.stderr)
    return TSID_VENV / "bin" / "python"


class TsidWorker:
    """The TSID process (tools/tsid_worker.py) and its pickle protocol."""

    def __init__(self):
        # one thread, as escher's tick: the locally built libtsid links OpenMP (Eigen's parallel
        # products in eiquadprog), and on the loaded 2-core machine its spinning threads made the
        # solve 0.25 ms or 100 ms at random (measured); with one thread it is 0.25 ms every tick
        env = dict(os.environ, OMP_NUM_THREADS="1")
        self.proc = subprocess.Popen([str(tsid_python()), str(TOOLS / "tsid_worker.py")],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, env=env)

    def ask(self, msg: dict) -> dict:
        pickle.dump(msg, self.proc.stdin)
        self.proc.stdin.flush()
        try:
            return pickle.load(self.proc.stdout)
        except EOFError:
            raise RuntimeError(f"the TSID worker exited (code {self.proc.wait()}); see its stderr") from None

    def close(self) -> None:
        if self.proc.poll() is None:
            pickle.dump({"quit": True}, self.proc.stdin)
            self.proc.stdin.flush()
            self.proc.wait(10)


def tsid_setup(ctrl, q0: np.ndarray) -> dict:
    """The TSID problem equivalent to the controller's current one (table in the docstring)."""
    m, cfg = ctrl.model, ctrl.config
    w, g = cfg.weights, cfg.gains
    omega = ctrl.tasks["dcm"].omega
    k = np.array([cfg.dcm.k_xi, cfg.dcm.k_xi, cfg.dcm.k_xi_z])
    contacts = []
    for c in ctrl.qp.contacts:
        hand_task = ctrl.tasks.get(f"hand_wrench.{c}")
        ref = hand_task is not None and hand_task.scale > 0.0
        contacts.append(dict(
            name=c, frame=CONTACT_FRAMES[c], points=m.contacts[c].points, mu=ctrl.contacts[c].mu,
            fmax=cfg.limits.foot_max_force if c in FEET else cfg.limits.hand_max_force,
            force_ref=hand_task.wrench if ref else None,
            force_weights=np.array([w.hand_wrench] * 3 + [w.hand_torque] * 3) * (hand_task.scale if ref else 0),
            w_force=1.0 if ref else w.lambda_rho))
    ctx = TaskContext(m, ctrl.qp.layout, 0.0, cfg, ctrl.contacts)
    jw = ctrl.tasks["posture"].joint_weights(ctx)
    posture_kp, posture_kd, _ = ctrl.tasks["posture"].gains(ctx)     # per joint: free arms and neck stiffer
    return dict(
        urdf=str(m.urdf_path), package_dir=str(m.urdf_path.parent), joint_names=list(m.joint_names),
        q0=q0, contacts=contacts, com_ref=ctrl.com_reference, pelvis_rotation=ctrl.tasks["pelvis_orientation"].rotation_ref,
        base_frame=BASE_FRAME, q_posture=ctrl.q_posture, effort_limits=m.effort_limits,
        posture_masks={"high": (jw >= 0.5).astype(float), "low": (jw < 0.5).astype(float)},
        joint_horizon=cfg.limits.joint_horizon, qdd_max=cfg.limits.qdd_max,
        weights=dict(com=w.momentum_linear, am=w.momentum_angular / m.mass ** 2, pelvis=w.pelvis_orientation,
                     posture_high=w.posture, posture_low=w.posture_legs),
        gains=dict(com_kp=omega * k, com_kd=omega + k, am_kd=g.angular_momentum_kd, pelvis_kp=g.pelvis_kp,
                   pelvis_kd=g.pelvis_kd, posture_kp=posture_kp, posture_kd=posture_kd,
                   contact_kd=g.contact_kd))


def compare(loop, blocks: int, block_ticks: int) -> dict:
    """Alternating blocks: escher controls the robot for a block (closed loop, timed as
    escher_closed_loop_*), then escher and TSID each solve that block's states in a tight loop
    (the same replay on both sides: the medians, p99 and ratios); medians and p99."""
    ctrl, world = loop.ctrl, loop.world
    worker = TsidWorker()
    try:
        st = world.state()
        sizes = worker.ask({"setup": tsid_setup(ctrl, st.q)})
        closed, esc, esc_cpu, ts, ts_cpu, tau_diff, normals, fails = [], [], [], [], [], [], {}, 0
        for _ in range(blocks):
            states, taus = [], []
            integral = ctrl.tasks["posture"].integral_state()      # the replay starts from the block's
            for _ in range(block_ticks):
                st = world.state()
                t0 = time.perf_counter()
                res = ctrl.step(st.q, st.v, st.time)
                closed.append(time.perf_counter() - t0)
                states.append((st.time, st.q, st.v))
                taus.append(res.tau)
                world.step(res.tau)
            ctrl.tasks["posture"].set_integral_state(integral)
            for (t, q, v), tau in zip(states, taus):     # the replay: the same answer, timed alone
                t0, c0 = time.perf_counter(), time.thread_time()
                res = ctrl.step(q, v, t)
                esc.append(time.perf_counter() - t0)
                esc_cpu.append(time.thread_time() - c0)
                if not np.array_equal(res.tau, tau):
                    raise RuntimeError("the replayed tick commanded other torques than in the closed loop")
            out = worker.ask({"states": states})
            ts += out["times"]
            ts_cpu += out["cpu"]
            fails += out["fails"]
            tau_diff.append(float(np.sqrt(np.mean((out["tau"] - taus[-1]) ** 2))))
            normals = out["normal"]
        qp = ctrl.qp
        esc_ms, ts_ms = np.array(esc) * 1e3, np.array(ts) * 1e3
        closed_ms = np.array(closed) * 1e3
        return {
            "escher_closed_loop_median_ms": float(np.median(closed_ms)),
            "escher_closed_loop_p99_ms": float(np.percentile(closed_ms, 99)),
            "escher_median_ms": float(np.median(esc_ms)), "escher_p99_ms": float(np.percentile(esc_ms, 99)),
            "tsid_median_ms": float(np.median(ts_ms)), "tsid_p99_ms": float(np.percentile(ts_ms, 99)),
            "ratio": float(np.median(esc_ms) / np.median(ts_ms)),
            "escher_cpu_median_ms": float(np.median(esc_cpu) * 1e3), "tsid_cpu_median_ms": float(np.median(ts_cpu) * 1e3),
            "cpu_ratio": float(np.median(esc_cpu) / np.median(ts_cpu)),
            "ticks": len(esc), "blocks": blocks, "block_ticks": block_ticks,
            "escher_qp": {"variables": qp.nz, "rows": qp.m - 6, "equality_rows": 0,
                          "solver": "DAQP (dense dual active set)", "fallbacks": loop.fallbacks},
            "tsid_qp": {"variables": sizes["nVar"], "equality_rows": sizes["nEq"], "inequality_rows": sizes["nIn"],
                        "solver": "eiquadprog (SolverHQuadProgFast)", "failed_solves": fails,
                        "versions": sizes["versions"]},
            "tsid_minus_escher_tau_rms_nm": float(np.median(tau_diff)),
            "tsid_normal_forces_n": normals,
            "robot_weight_n": float(ctrl.model.mass * -ctrl.model.gravity[2]),
        }
    finally:
        worker.close()


def print_report(r: dict) -> None:
    e, t = r["escher_qp"], r["tsid_qp"]
    print(f"controller tick, escher vs TSID, same ESCHER URDF and states, {r['ticks']} ticks each in "
          f"{r['blocks']} alternating blocks of {r['block_ticks']}:")
    print(f"  escher  median {r['escher_median_ms']:.3f} ms  p99 {r['escher_p99_ms']:.3f} ms   "
          f"({e['variables']} variables, {e['rows']} rows of which {e['equality_rows']} equalities; {e['solver']})")
    print(f"  TSID    median {r['tsid_median_ms']:.3f} ms  p99 {r['tsid_p99_ms']:.3f} ms   "
          f"({t['variables']} variables, {t['equality_rows']} equalities + {t['inequality_rows']} inequalities; "
          f"{t['solver']}; {t['failed_solves']} failed)")
    print(f"  escher in the closed loop (each tick after a PyBullet step in the same process): median "
          f"{r['escher_closed_loop_median_ms']:.3f} ms  p99 {r['escher_closed_loop_p99_ms']:.3f} ms")
    print(f"  ratio escher/TSID (medians) {r['ratio']:.2f};  in CPU time of the ticking thread (less sensitive "
          f"to other load): escher {r['escher_cpu_median_ms']:.3f} ms, TSID {r['tsid_cpu_median_ms']:.3f} ms, "
          f"ratio {r['cpu_ratio']:.2f}")
    nf = ", ".join(f"{c} {f:.1f} N" for c, f in r["tsid_normal_forces_n"].items())
    print(f"  sanity: TSID's normal forces {nf} (robot weight {r['robot_weight_n']:.1f} N); "
          f"rms torque difference TSID - escher {r['tsid_minus_escher_tau_rms_nm']:.2f} N m")

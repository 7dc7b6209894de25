"""TSID side of `tools/bench_controller.py --compare-tsid`: runs in build/tsid-venv (TSID 1.10,
pin 4.0.0; tools/tsid_venv.sh), never in the project's .venv, and imports nothing of escher.

Protocol (pickle over stdin / the original stdout; everything TSID prints goes to stderr):
  -> {"setup": {...}}  (URDF, joint names, contacts with corner points, mu, force limits, the
                        hand's force reference, task weights and gains, CoM and pelvis references)
  <- {"nVar", "nEq", "nIn", "versions"}
  -> {"states": [(t, q, v), ...]}   (escher's joint order; Pinocchio free-flyer convention)
  <- {"times": [s, ...], "cpu": [s, ...], "fails": n, "tau": [...], "normal": {contact: N}}
  -> {"quit": True}

One TSID tick = formulation.computeProblemData(t, q, v) (Pinocchio's update and every task and
contact) + SolverHQuadProgFast.solve (eiquadprog) + getActuatorForces, timed with perf_counter
(wall) and thread_time (CPU of this thread).
"""
from __future__ import annotations

import os
import pickle
import sys
import time

import numpy as np
import pinocchio as pin
import tsid


def build(s: dict):
    robot = tsid.RobotWrapper(s["urdf"], [s["package_dir"]], pin.JointModelFreeFlyer(), False)
    model = robot.model()
    pin_names = [model.names[i] for i in range(2, model.njoints)]
    user_of_pin = np.array([s["joint_names"].index(n) for n in pin_names])   # q_pin[7+i] = q_user[7+user_of_pin[i]]
    perm_q = np.concatenate([np.arange(7), 7 + user_of_pin])
    perm_v = np.concatenate([np.arange(6), 6 + user_of_pin])
    inv = pin_names.index
    to_user = np.array([inv(n) for n in s["joint_names"]])                    # tau_user = tau_pin[to_user]
    form = tsid.InverseDynamicsFormulationAccForce("tsid", robot, False)
    q0 = s["q0"][perm_q]
    v0 = np.zeros(robot.nv)
    form.computeProblemData(0.0, q0, v0)
    data = form.data()
    w, g = s["weights"], s["gains"]
    keep = []
    for c in s["contacts"]:
        contact = tsid.Contact6d(c["name"], robot, c["frame"], np.asarray(c["points"]).T.copy(),
                                 np.array([0.0, 0.0, 1.0]), c["mu"], 0.0, c["fmax"])
        contact.setKp(np.zeros(6))
        contact.setKd(g["contact_kd"] * np.ones(6))
        contact.setReference(robot.framePosition(data, model.getFrameId(c["frame"])))
        if c.get("force_ref") is not None:
            contact.setForceReference(np.asarray(c["force_ref"], dtype=float))
            contact.setRegularizationTaskWeightVector(np.asarray(c["force_weights"], dtype=float))
        form.addRigidContact(contact, c["w_force"])      # motion: hard (priority 0), TSID's default
        keep.append(contact)
    com = tsid.TaskComEquality("com", robot)
    com.setKp(np.asarray(g["com_kp"], dtype=float))
    com.setKd(np.asarray(g["com_kd"], dtype=float))
    com_traj = tsid.TrajectoryEuclidianConstant("com_ref", np.asarray(s["com_ref"], dtype=float))
    com.setReference(com_traj.computeNext())
    form.addMotionTask(com, w["com"], 1, 0.0)
    am = tsid.TaskAMEquality("am", robot)
    am.setKp(np.zeros(3))
    am.setKd(g["am_kd"] * np.ones(3))
    am.setReference(tsid.TrajectorySample(3))
    form.addMotionTask(am, w["am"], 1, 0.0)
    pelvis = tsid.TaskSE3Equality("pelvis", robot, s["base_frame"])
    pelvis.setKp(g["pelvis_kp"] * np.ones(6))
    pelvis.setKd(g["pelvis_kd"] * np.ones(6))
    pelvis.setMask(np.array([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]))
    H = robot.framePosition(data, model.getFrameId(s["base_frame"]))
    H.rotation = np.asarray(s["pelvis_rotation"], dtype=float)
    pelvis.setReference(tsid.TrajectorySE3Constant("pelvis_ref", H).computeNext())
    form.addMotionTask(pelvis, w["pelvis"], 1, 0.0)
    postures = []
    for level in ("high", "low"):      # escher's per-joint posture weights: 1 and 1e-4
        mask = np.asarray(s["posture_masks"][level], dtype=float)[user_of_pin]
        if not mask.any():
            continue
        posture = tsid.TaskJointPosture(f"posture_{level}", robot)
        posture.setKp(np.asarray(g["posture_kp"], dtype=float)[user_of_pin])      # per joint (free arms stiffer)
        posture.setKd(np.asarray(g["posture_kd"], dtype=float)[user_of_pin])
        posture.setMask(mask)
        posture.setReference(tsid.TrajectoryEuclidianConstant(
            f"posture_ref_{level}", np.asarray(s["q_posture"], dtype=float)[user_of_pin]).computeNext())
        form.addMotionTask(posture, w[f"posture_{level}"], 1, 0.0)
        postures.append(posture)
    act = tsid.TaskActuationBounds("torque_limits", robot)
    tau_max = np.asarray(s["effort_limits"], dtype=float)[user_of_pin]
    act.setBounds(-tau_max, tau_max)
    form.addActuationTask(act, 1.0, 0, 0.0)
    bounds = tsid.TaskJointPosVelAccBounds("joint_limits", robot, s["joint_horizon"], False)
    bounds.setPositionBounds(model.lowerPositionLimit[7:], model.upperPositionLimit[7:])
    bounds.setVelocityBounds(1e3 * np.ones(robot.na))
    bounds.setAccelerationBounds(s["qdd_max"] * np.ones(robot.na))
    bounds.setImposeBounds(True, False, False, True)
    form.addMotionTask(bounds, 1.0, 0, 0.0)
    solver = tsid.SolverHQuadProgFast("eiquadprog")
    solver.resize(form.nVar, form.nEq, form.nIn)
    keep += [com, com_traj, am, pelvis, *postures, act, bounds]
    return dict(robot=robot, form=form, solver=solver, perm_q=perm_q, perm_v=perm_v, to_user=to_user,
                contacts=keep[:len(s["contacts"])], keep=keep)


def run_states(ctx: dict, states) -> dict:
    form, solver = ctx["form"], ctx["solver"]
    times, cpu, fails, tau, normal = [], [], 0, None, {}
    for t, q, v in states:
        qp, vp = np.asarray(q)[ctx["perm_q"]], np.asarray(v)[ctx["perm_v"]]
        t0, c0 = time.perf_counter(), time.thread_time()
        hqp = form.computeProblemData(float(t), qp, vp)
        sol = solver.solve(hqp)
        tau = form.getActuatorForces(sol)
        times.append(time.perf_counter() - t0)
        cpu.append(time.thread_time() - c0)
        fails += int(sol.status != 0)
    if tau is not None:
        tau = np.asarray(tau)[ctx["to_user"]]
        for c in ctx["contacts"]:
            normal[c.name] = float(c.getNormalForce(form.getContactForce(c.name, sol)))
    return {"times": times, "cpu": cpu, "fails": fails, "tau": tau, "normal": normal}


def main() -> int:
    out = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)                          # TSID's own prints go to stderr, not into the protocol
    inp = sys.stdin.buffer
    ctx = None
    while True:
        msg = pickle.load(inp)
        if "quit" in msg:
            return 0
        if "setup" in msg:
            ctx = build(msg["setup"])
            reply = {"nVar": ctx["form"].nVar, "nEq": ctx["form"].nEq, "nIn": ctx["form"].nIn,
                     "versions": {"tsid": getattr(tsid, "__version__", "?"), "pinocchio": pin.__version__}}
        else:
            reply = run_states(ctx, msg["states"])
        pickle.dump(reply, out)
        out.flush()


if __name__ == "__main__":
    sys.exit(main())

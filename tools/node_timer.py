#!/usr/bin/env python3
"""Run one escher node with CPU timers around chosen functions (tools/bench_graph.py --profile).

    python tools/node_timer.py OUT.json MODULE [--ros-args ...]

Imports MODULE (e.g. escher_comms.comms_manager), wraps the functions of `TARGETS` that exist
(a name that does not resolve is skipped) and calls MODULE.main(). Every wrapper adds the calling
thread's CPU time (time.thread_time) spent inside the function, inclusive and exclusive of the
other wrapped functions it calls, so the exclusive times partition the CPU of the wrapped calls.
Every 0.5 s the totals go to OUT.json ({"name": [calls, inclusive_s, exclusive_s]} and the
process's thread CPU), so a benchmark can take the difference over a window. No node file is
changed; the cost of a wrapper is about 1 us per call.
"""
from __future__ import annotations

import importlib
import json
import os
import sys
import threading
import time
from pathlib import Path

TARGETS = [
    # every node
    "rclpy.publisher:Publisher.publish",
    "rclpy.serialization:deserialize_message",
    "escher_ros.intake:take",
    "escher_ros.intake:ReadyWaiter.wait",
    "rclpy.executors:SingleThreadedExecutor._spin_once_impl",
    "rclpy.executors:MultiThreadedExecutor._spin_once_impl",
    "rclpy.executors:Executor._execute_subscription",
    "rclpy.executors:Executor._execute_service",
    "rclpy.executors:Executor._execute_timer",
    # comms manager
    "escher_core.sim.world:EscherWorld.step",
    "escher_core.sim.world:EscherWorld.state",
    "escher_core.sim.world:EscherWorld.ankle_wrench",
    "escher_core.sim.world:EscherWorld.imu",
    "escher_core.sim.world:EscherWorld.ground_truth",
    "escher_core.sim.world:EscherWorld.joint_hold_efforts",
    "escher_comms.comms_manager:CommsManager.publish_sensors",
    "escher_comms.comms_manager:CommsManager.publish_ground_truth",
    "escher_comms.comms_manager:CommsManager.wait_for_command",
    "escher_comms.comms_manager:CommsManager.poll_commands",
    "escher_comms.comms_manager:CommsManager.on_command",
    "escher_comms.comms_manager:CommsManager.run",
    # controller
    "escher_core.model.robot_model:RobotModel.update",
    "escher_core.model.robot_model:RobotModel.update_kinematics",
    "escher_core.control.tasks.dcm:DcmTask.term",
    "escher_core.control.tasks.angular_momentum:AngularMomentumTask.term",
    "escher_core.control.tasks.pelvis_orientation:PelvisOrientationTask.term",
    "escher_core.control.tasks.posture:PostureTask.term",
    "escher_core.control.tasks.contact_acceleration:ContactAccelerationTask.term",
    "escher_core.control.tasks.hand_wrench:HandWrenchTask.term",
    "escher_core.control.qp:WholeBodyQP.build",
    "escher_core.control.qp:WholeBodyQP.solve",
    "osqp.interface:OSQP.update",
    "osqp.interface:OSQP.solve",
    "escher_core.control.controller:MomentumController.step",
    "escher_control.momentum_controller:MomentumControllerNode.on_fast_message",
    "escher_control.momentum_controller:MomentumControllerNode.on_joint_states",
    "escher_control.momentum_controller:MomentumControllerNode._state",
    "escher_control.momentum_controller:MomentumControllerNode.publish_status",
    # motion manager
    "escher_motion.motion_manager:MotionManagerNode.on_sensor",
    "escher_motion.motion_manager:MotionManagerNode.on_joint_states",
    "escher_motion.motion_manager:MotionManagerNode.publish",
    "escher_core.motion.kinematics:MotionKinematics.inputs",
    "escher_core.motion.manager:MotionManager.tick",
    "escher_core.messages:robot_configuration",
    # friction estimator
    "escher_friction.friction_estimator:FrictionEstimator.on_message",
    "escher_friction.friction_estimator:FrictionEstimator.on_sensor",
    "escher_core.friction.ticks:TickAssembler.add",
    "escher_core.friction.run:EstimationRun.step",
    "escher_core.messages:cdr_header_stamp_nanoseconds",
]

STATS: dict[str, list] = {}
_local = threading.local()


def _wrap(fn, key: str):
    stat = STATS.setdefault(key, [0, 0.0, 0.0])
    clock = time.thread_time

    def timed(*args, **kwargs):
        stack = getattr(_local, "stack", None)
        if stack is None:
            stack = _local.stack = []
        t0 = clock()
        stack.append(0.0)
        try:
            return fn(*args, **kwargs)
        finally:
            dt = clock() - t0
            child = stack.pop()
            stat[0] += 1
            stat[1] += dt
            stat[2] += dt - child
            if stack:
                stack[-1] += dt
    timed.__wrapped__ = fn
    return timed


def install(targets=TARGETS) -> list[str]:
    """Wrap every target that resolves (in its class or module and in every module that imported
    it by name); returns the names wrapped."""
    done = []
    for spec in targets:
        mod_name, _, qual = spec.partition(":")
        try:
            mod = importlib.import_module(mod_name)
        except ImportError:
            continue
        *owners, attr = qual.split(".")
        owner = mod
        for o in owners:
            owner = getattr(owner, o, None)
        fn = getattr(owner, attr, None) if owner is not None else None
        if fn is None or getattr(fn, "__wrapped__", None) is not None:
            continue
        w = _wrap(fn, qual)
        setattr(owner, attr, w)
        if not owners:                          # a module function: rebind where imported by name
            for m in list(sys.modules.values()):
                if getattr(m, attr, None) is fn:
                    setattr(m, attr, w)
        done.append(qual)
    return done


def _dump(path: Path) -> None:
    from node_profile import thread_cpu
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps({"functions": {k: list(v) for k, v in STATS.items()},
                               "threads": thread_cpu(os.getpid()), "time": time.monotonic()}))
    tmp.replace(path)


def main() -> int:
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    out, module = Path(sys.argv[1]), sys.argv[2]
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    node_module = importlib.import_module(module)
    install()

    def dumper():
        while True:
            time.sleep(0.5)
            _dump(out)
    threading.Thread(target=dumper, name="node_timer dump", daemon=True).start()
    argv = [module, *sys.argv[3:]]
    sys.argv = argv
    try:
        return node_module.main(argv)
    finally:
        _dump(out)


if __name__ == "__main__":
    sys.exit(main())

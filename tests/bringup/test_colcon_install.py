"""The workspace built by colcon (a copy install, not symlinked) into a fresh prefix runs by itself:
its nodes start from the prefix with the repository on no path (no PYTHONPATH to the source, the
editable install masked, cwd elsewhere), find their data through the ament index and publish.

The build takes 1-4 min on this machine (escher_interfaces' rosidl build is most of it): once per
test session."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from escher_core import paths, topics
from tests.graph.support import Probe, domain, ros_env

pytestmark = [pytest.mark.dds, pytest.mark.slow,
              pytest.mark.timeout(2400)]   # the colcon build (fixture) is 1-4 min alone, >10 min on a loaded machine
ROOT = paths.repo_root()
VENV = Path(sys.prefix)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
WHERE = """
import json, escher_core, escher_ros, escher_comms, escher_description
from escher_core import paths
print(json.dumps({"modules": [m.__file__ for m in (escher_core, escher_ros, escher_comms, escher_description)],
                  "config": str(paths.config("comms_manager.yaml")),
                  "urdf": str(paths.robot_description("escher.urdf"))}))
"""


@pytest.fixture(scope="session")
def colcon(tmp_path_factory):
    """(install prefix, a folder to run in) of a fresh colcon build of escher_ws/src."""
    base = tmp_path_factory.mktemp("colcon")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "ESCHER_ROOT")}
    env.update(AMENT_PREFIX_PATH=str(VENV), CMAKE_PREFIX_PATH=str(VENV), PATH=f"{VENV / 'bin'}:{env['PATH']}")
    cmd = [str(VENV / "bin" / "colcon"), "--log-base", str(base / "log"), "build",
           "--base-paths", str(ROOT / "escher_ws" / "src"), "--build-base", str(base / "build"),
           "--install-base", str(base / "install"),
           "--cmake-args", f"-DPython3_EXECUTABLE={sys.executable}", "-DBUILD_TESTING=OFF"]
    out = subprocess.run(cmd, cwd=base, env=env, capture_output=True, text=True, timeout=3000)
    assert out.returncode == 0, out.stdout[-4000:] + out.stderr[-4000:]
    elsewhere = base / "run"
    elsewhere.mkdir()
    return base / "install", elsewhere


def installed_env(install: Path, run_dir: Path, domain_id: int) -> dict[str, str]:
    """What a user has after `source install/setup.bash`, minus any way back to the source tree:
    no PYTHONPATH or ESCHER_ROOT of ours, and the venv's editable-install finder shadowed by a
    no-op (a module of the same name first on PYTHONPATH)."""
    shims = run_dir / "no_editable"
    shims.mkdir(exist_ok=True)
    for finder in (VENV / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}"
                   / "site-packages").glob("__editable__*_finder.py"):
        (shims / finder.name).write_text("def install():\n    pass\n")
    env = {k: v for k, v in ros_env(domain_id).items() if k not in ("PYTHONPATH", "ESCHER_ROOT", "AMENT_PREFIX_PATH")}
    env.update(PYTHONPATH=str(shims), AMENT_PREFIX_PATH=str(VENV), ROS_HOME=str(run_dir / "ros_home"))
    return env


def sourced(install: Path, *cmd: str) -> list[str]:
    return ["bash", "-c", f'source "{install}/setup.bash" && exec "$0" "$@"', *cmd]


def test_every_executable_is_where_ros2_run_looks(colcon):
    install, _ = colcon
    out = subprocess.run([sys.executable, str(ROOT / "tools" / "check_colcon.py"), str(install)],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stdout + out.stderr


def test_code_and_data_come_from_the_install(colcon):
    install, run_dir = colcon
    out = subprocess.run(sourced(install, sys.executable, "-c", WHERE), cwd=run_dir, capture_output=True, text=True,
                         env=installed_env(install, run_dir, domain("colcon_install")), timeout=120)
    assert out.returncode == 0, out.stderr
    where = json.loads(out.stdout)
    for path in [*where["modules"], where["config"], where["urdf"]]:
        assert Path(path).is_relative_to(install) and Path(path).is_file(), path
    assert Path(where["config"]).parent == install / "escher_core" / "share" / "escher_core" / "config"


def test_installed_nodes_start_and_publish(colcon):
    install, run_dir = colcon
    d = domain("colcon_install")
    env = installed_env(install, run_dir, d)
    exes = [install / "escher_comms" / "lib" / "escher_comms" / "comms_manager",
            install / "escher_description" / "lib" / "escher_description" / "robot_state_publisher"]
    logs = [open(run_dir / f"{exe.name}.log", "w") for exe in exes]
    procs = [subprocess.Popen(sourced(install, str(exe)), cwd=run_dir, env=env, stdout=log, stderr=subprocess.STDOUT)
             for exe, log in zip(exes, logs)]
    try:
        with Probe(d) as probe:
            joints, description = [], []
            probe.node.create_subscription(JointState, topics.JOINT_STATES, joints.append, 10)
            probe.node.create_subscription(String, topics.ROBOT_DESCRIPTION, description.append, LATCHED)
            ok = probe.spin_until(lambda: len(joints) > 10 and description, 180)
            output = "".join((run_dir / f"{exe.name}.log").read_text() for exe in exes)
            assert ok, output[-3000:]
            assert len(joints[-1].name) == 38
            assert description[0].data == paths.robot_description("escher.urdf").read_text()
    finally:
        for proc in procs:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(20)
            except subprocess.TimeoutExpired:
                proc.kill()
        for log in logs:
            log.close()

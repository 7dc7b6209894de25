"""Build the message packages (rosidl, plain CMake) and install them into the venv prefix:
tf2_msgs (escher_ws/underlay: PyPI has no wheel of it) and escher_interfaces.

Usage: python tools/build_interfaces.py   (run with the venv's python; `make setup` does)

First repairs the known defect of the ROS message wheels (facts.md): their
`*__rosidl_generator_pyExport.cmake` files name the wheel builder's Python and numpy include
folders, and CMake refuses "non-existent path" includes. Rewriting them to this interpreter's
folders is idempotent.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
import sysconfig
from pathlib import Path

import numpy

ROOT = Path(__file__).resolve().parents[1]
SOURCES = [ROOT / "escher_ws" / "underlay" / "tf2_msgs", ROOT / "escher_ws" / "src" / "escher_interfaces"]
PREFIX = Path(sys.prefix)
BUILDER_INCLUDE = re.compile(
    r"/opt/python/cp311-cp311/(include/python3\.11|lib/python3\.11/site-packages/numpy/_core/include)")


def repair_wheel_exports(prefix: Path) -> int:
    """Point the message wheels' exported include folders at this interpreter; returns files changed."""
    python_include = sysconfig.get_paths()["include"]
    numpy_include = numpy.get_include()
    changed = 0
    for path in (prefix / "share").glob("*/cmake/*__rosidl_generator_pyExport.cmake"):
        text = path.read_text()
        fixed = BUILDER_INCLUDE.sub(
            lambda m: python_include if m.group(1).startswith("include") else numpy_include, text)
        if fixed != text:
            path.write_text(fixed)
            changed += 1
    return changed


def run(cmd: list[str], env: dict[str, str]) -> None:
    print("+", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, env=env)


def main() -> int:
    print(f"repaired {repair_wheel_exports(PREFIX)} wheel export file(s)")
    env = dict(os.environ, CMAKE_PREFIX_PATH=str(PREFIX), AMENT_PREFIX_PATH=str(PREFIX))
    env["PATH"] = f"{PREFIX / 'bin'}:{env.get('PATH', '')}"
    for source in SOURCES:
        build = ROOT / "build" / source.name
        build.mkdir(parents=True, exist_ok=True)
        run(["cmake", "-S", str(source), "-B", str(build), "-DBUILD_TESTING=OFF",
             f"-DCMAKE_INSTALL_PREFIX={PREFIX}", f"-DPython3_EXECUTABLE={sys.executable}",
             "-DCMAKE_BUILD_TYPE=Release"], env)
        run(["cmake", "--build", str(build), "-j", str(os.cpu_count() or 2)], env)
        run(["cmake", "--install", str(build)], env)
    return 0


if __name__ == "__main__":
    sys.exit(main())

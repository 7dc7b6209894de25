"""Every ROS package declares what its Python code imports (issue 17: declared dependencies).

The imports are read with ast (module level and inside functions, docstrings do not count); the
standard library and the package itself are left out; every other top-level module must be an
exec_depend / depend of the package's package.xml under its rosdep key: a ROS package under its own
name, a Python library under the rosdep key of the Debian package where one exists
(python3-numpy), else under the pip key python3-<name>-pip."""
from __future__ import annotations

import ast
import importlib.util
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "escher_ws" / "src"
# import name -> rosdep key, for the non-ROS libraries the packages use
PYTHON_KEYS = {
    "numpy": "python3-numpy", "scipy": "python3-scipy", "yaml": "python3-yaml",
    "matplotlib": "python3-matplotlib", "pinocchio": "pinocchio",
    "pybullet": "python3-pybullet-pip", "daqp": "python3-daqp-pip", "highspy": "python3-highspy-pip",
    "mcap": "python3-mcap-pip", "rosbags": "python3-rosbags-pip", "viser": "python3-viser-pip",
    "ahrs": "python3-ahrs-pip",
}
PACKAGES = sorted(p.name for p in SRC.iterdir() if (p / p.name / "__init__.py").exists())


def imported_modules(package_dir: Path) -> set[str]:
    """Top-level names of every `import x` / `from x import y` (absolute) in the package's .py files."""
    found: set[str] = set()
    for path in package_dir.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                found.update(a.name.split(".")[0] for a in node.names)
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                found.add(node.module.split(".")[0])
    return found


def declared(package: str) -> set[str]:
    root = ET.parse(SRC / package / "package.xml").getroot()
    return {e.text.strip() for tag in ("depend", "exec_depend") for e in root.iter(tag)}


def ros_packages() -> set[str]:
    """The workspace's own packages: declared under their own name."""
    return {p.name for p in SRC.iterdir() if (p / "package.xml").exists()}


@pytest.mark.parametrize("package", PACKAGES)
def test_package_xml_declares_every_import(package):
    imports = imported_modules(SRC / package / package) - set(sys.stdlib_module_names) - {package, "__future__"}
    assert imports, f"{package}: no imports found (the scan is broken)"
    unknown = sorted(m for m in imports if m not in PYTHON_KEYS and m not in ros_packages()
                     and not _is_ros_message_or_client_library(m))
    assert not unknown, f"{package} imports {unknown}: add their rosdep keys to PYTHON_KEYS and package.xml"
    needed = {PYTHON_KEYS.get(m, m) for m in imports}
    missing = sorted(needed - declared(package))
    assert not missing, f"{package}/package.xml lacks <exec_depend> for {missing}"


def _is_ros_message_or_client_library(module: str) -> bool:
    """A ROS 2 package from the Jazzy wheels (rclpy, std_msgs, ament_index_python, ...)."""
    spec = importlib.util.find_spec(module)
    return spec is not None and spec.origin is not None and "site-packages" in spec.origin \
        and (module.startswith(("rclpy", "rcl_", "ament_", "builtin_interfaces", "rosgraph_msgs", "tf2_"))
             or module.endswith(("_msgs", "_srvs", "_interfaces")))

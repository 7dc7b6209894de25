"""Where the project's data files live (URDFs, parameter and scenario files, interfaces, logs).

Installed (a colcon build, not symlinked): `<prefix>/share/escher_core/config/` and
`<prefix>/share/escher_core/robot_description/`, found through the ament index
(AMENT_PREFIX_PATH, which the install's setup.bash sets), as a ROS package's share folder is.
Run from the source tree (the editable .venv of `make setup`): the repository's own `config/` and
`robot_description/`, so that data and code come from the same place and an edit applies at once.
ESCHER_ROOT, a folder holding `config/` and `robot_description/`, overrides both.
"""
from __future__ import annotations

import os
from pathlib import Path

from escher_core.topics import ROBOT_DESCRIPTION as DESCRIPTION_FOLDER   # the folder has the topic's name

PACKAGE = "escher_core"
_HERE = Path(__file__).resolve()


def source_root() -> Path | None:
    """The repository root when this module runs from the source tree (editable install), else None."""
    root = _HERE.parents[4]   # escher_ws/src/escher_core/escher_core/paths.py
    if _HERE.parents[2] == root / "escher_ws" / "src" and (root / "config").is_dir():
        return root
    return None


def package_share(package: str) -> Path | None:
    """`<prefix>/share/<package>` of an installed ROS package found through the ament index, or
    None (not installed, or no AMENT_PREFIX_PATH)."""
    try:
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
    except ImportError:
        return None
    try:
        return Path(get_package_share_directory(package))
    except (PackageNotFoundError, OSError, ValueError):   # OSError: AMENT_PREFIX_PATH not set
        return None


def data_root() -> Path:
    """The folder that holds config/ and robot_description/ (see the module docstring)."""
    env = os.environ.get("ESCHER_ROOT")
    if env:
        return Path(env).resolve()
    root = source_root()
    if root is not None:
        return root
    share = package_share(PACKAGE)
    if share is not None and (share / "config").is_dir():
        return share
    raise FileNotFoundError(
        f"escher data (config/, robot_description/) not found: {PACKAGE} runs from {_HERE.parents[1]}, "
        f"and the ament index has no share/{PACKAGE}/config (source the install's setup.bash, which "
        "sets AMENT_PREFIX_PATH, or set ESCHER_ROOT)")


def repo_root() -> Path:
    """The repository (source tree) root: bags/, tools/, build/. FileNotFoundError when installed."""
    env = os.environ.get("ESCHER_ROOT")
    root = Path(env).resolve() if env else source_root()
    if root is None:
        raise FileNotFoundError(f"{PACKAGE} is installed ({_HERE.parents[1]}), not run from the source tree")
    return root


def work_dir(name: str) -> Path:
    """A folder for a command's output (logs, plots): build/<name> in the source tree, else
    $ROS_HOME/escher/<name> (ROS_HOME defaults to ~/.ros, as ROS 2's own logs)."""
    root = source_root()
    if root is not None:
        return root / "build" / name
    home = Path(os.environ.get("ROS_HOME") or Path.home() / ".ros")
    return home / "escher" / name


def robot_description(name: str) -> Path:
    """Path of a file in robot_description/, e.g. "escher.urdf"."""
    return data_root() / DESCRIPTION_FOLDER / name


def config(name: str) -> Path:
    """Path of a file in config/, e.g. "momentum_controller.yaml"."""
    return data_root() / "config" / name

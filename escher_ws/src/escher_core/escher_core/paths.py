"""Where the project's data files live (URDFs, parameter and scenario files, bags).

The repository root is found from this file's location (editable install), or from the
environment variable ESCHER_ROOT when the package is installed elsewhere.
"""
from __future__ import annotations

import os
from pathlib import Path


def repo_root() -> Path:
    """The folder that holds robot_description/ and config/."""
    env = os.environ.get("ESCHER_ROOT")
    if env:
        return Path(env).resolve()
    # escher_ws/src/escher_core/escher_core/paths.py -> repository root
    return Path(__file__).resolve().parents[4]


def robot_description(name: str) -> Path:
    """Path of a file in robot_description/, e.g. "escher.urdf"."""
    return repo_root() / "robot_description" / name


def config(name: str) -> Path:
    """Path of a file in config/, e.g. "momentum_controller.yaml"."""
    return repo_root() / "config" / name

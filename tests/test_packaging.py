"""The venv is an ament prefix: what `ros2 run PKG EXE` does resolves every escher executable."""
from __future__ import annotations

import configparser
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from ament_index_python.packages import get_package_prefix, get_package_share_directory

ROOT = Path(__file__).resolve().parents[1]
PREFIX = Path(sys.prefix)
PACKAGES = sorted(p.parent.name for p in (ROOT / "escher_ws" / "src").glob("*/package.xml"))


def setup_cfg_scripts(pkg: str) -> dict[str, str]:
    cfg = configparser.ConfigParser()
    cfg.read(ROOT / "escher_ws" / "src" / pkg / "setup.cfg")
    raw = cfg.get("options.entry_points", "console_scripts", fallback="")
    return dict((part.strip() for part in line.split("=", 1)) for line in raw.strip().splitlines() if "=" in line)


def all_executables() -> list[tuple[str, str, str]]:
    return [(pkg, exe, target) for pkg in PACKAGES for exe, target in setup_cfg_scripts(pkg).items()]


def test_workspace_has_every_package_of_the_design():
    assert set(PACKAGES) >= {"escher_interfaces", "escher_core", "escher_comms", "escher_motion",
                             "escher_control", "escher_friction", "escher_bringup"}


@pytest.mark.parametrize("pkg", PACKAGES)
def test_package_resolves_in_the_ament_index(pkg, monkeypatch):
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(PREFIX))
    assert Path(get_package_prefix(pkg)) == PREFIX
    assert (Path(get_package_share_directory(pkg)) / "package.xml").is_file()


def test_console_scripts_match_the_ros_packages():
    """pyproject's console scripts (.venv/bin) are exactly the packages' ament executables."""
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["scripts"]
    from_packages = {exe: target for _, exe, target in all_executables()}
    assert scripts == from_packages


@pytest.mark.parametrize("pkg,exe,target", all_executables())
def test_ros2_run_finds_and_starts_each_executable(pkg, exe, target, monkeypatch):
    """<prefix>/lib/<pkg>/<exe> exists and runs (the module imports; `escher --help` answers)."""
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(PREFIX))
    path = Path(get_package_prefix(pkg)) / "lib" / pkg / exe
    assert path.is_file() and os.access(path, os.X_OK)
    assert (PREFIX / "bin" / exe).is_file()
    if exe == "escher":
        out = subprocess.run([str(path), "--help"], capture_output=True, text=True, timeout=60)
        assert out.returncode == 0 and "usage: escher" in out.stdout
    else:
        module = target.split(":")[0]
        out = subprocess.run([sys.executable, "-c", f"import {module}"], capture_output=True, text=True, timeout=60)
        assert out.returncode == 0, out.stderr

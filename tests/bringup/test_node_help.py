"""Every node executable's --help prints its parameters (from its definition file) and exits 0
without starting anything; `escher --version` prints the installed version."""
from __future__ import annotations

import subprocess
import sys
import tomllib
from importlib import metadata
from pathlib import Path

import pytest
import rclpy

from escher_core import paths
from escher_core.params import schema
from escher_ros.node_main import run_node, wants_help

SCRIPTS = tomllib.loads((paths.repo_root() / "pyproject.toml").read_text())["project"]["scripts"]
NODES = sorted(name for name in SCRIPTS if name != "escher")
BIN = Path(sys.executable).parent


@pytest.mark.parametrize("node", NODES)
def test_node_help_lists_every_parameter(node):
    out = subprocess.run([str(BIN / node), "--help"], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith(f"usage: {node}")
    for name, spec in schema(node).specs.items():
        assert f"  {name} ({spec.type}, default {spec.default!r})" in out.stdout
        assert spec.accepted() in out.stdout


def test_help_starts_nothing():
    def no_node():
        raise AssertionError("--help constructed the node")
    assert run_node("friction_estimator", no_node, ["friction_estimator", "-h"]) == 0
    assert not rclpy.ok(), "--help initialised rclpy"


def test_help_is_only_the_nodes_own_argument():
    assert wants_help(["x", "--help"]) and wants_help(["x", "-h", "--ros-args", "-p", "a:=1"])
    assert not wants_help(["x", "--ros-args", "-r", "__node:=-h"]) and not wants_help(["x"])


def test_escher_version():
    out = subprocess.run([str(BIN / "escher"), "--version"], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and out.stdout.strip() == f"escher {metadata.version('escher')}"

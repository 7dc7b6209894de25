"""Make the venv an ament prefix for the escher packages, as `colcon build` would.

For every package under escher_ws/src (a folder with package.xml) this writes
  <prefix>/share/ament_index/resource_index/packages/<pkg>   (the marker ament_index looks for)
  <prefix>/share/<pkg>/package.xml
and for every console script in the package's setup.cfg
  <prefix>/lib/<pkg>/<exe>   (what `ros2 run <pkg> <exe>` executes)
escher_interfaces is installed by its own CMake build (tools/build_interfaces.py).
"""
from __future__ import annotations

import configparser
import shutil
import stat
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WORKSPACE = ROOT / "escher_ws" / "src"


def console_scripts(setup_cfg: Path) -> dict[str, str]:
    """{executable: "module:function"} from a setup.cfg's console_scripts entry points."""
    cfg = configparser.ConfigParser()
    cfg.read(setup_cfg)
    raw = cfg.get("options.entry_points", "console_scripts", fallback="")
    scripts = {}
    for line in raw.strip().splitlines():
        name, _, target = line.partition("=")
        if target:
            scripts[name.strip()] = target.strip()
    return scripts


def launcher(python: str, target: str) -> str:
    module, _, func = target.partition(":")
    return f"#!{python}\nimport sys\nfrom {module} import {func}\nsys.exit({func}())\n"


def install(prefix: Path) -> list[Path]:
    written = []
    for package_xml in sorted(WORKSPACE.glob("*/package.xml")):
        pkg_dir = package_xml.parent
        pkg = pkg_dir.name
        marker = prefix / "share" / "ament_index" / "resource_index" / "packages" / pkg
        marker.parent.mkdir(parents=True, exist_ok=True)
        marker.touch()
        share = prefix / "share" / pkg
        share.mkdir(parents=True, exist_ok=True)
        shutil.copy2(package_xml, share / "package.xml")
        setup_cfg = pkg_dir / "setup.cfg"
        if not setup_cfg.exists():
            continue
        for exe, target in console_scripts(setup_cfg).items():
            path = prefix / "lib" / pkg / exe
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(launcher(str(prefix / "bin" / "python"), target))
            path.chmod(path.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
            written.append(path)
    return written


def main() -> int:
    for path in install(Path(sys.prefix)):
        print(f"ament executable: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

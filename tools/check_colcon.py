"""After `make colcon`: every executable of the workspace is where `ros2 run` looks in colcon's install tree.

    .venv/bin/python tools/check_colcon.py build/colcon/install
"""
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from install_ament_index import WORKSPACE, console_scripts  # noqa: E402


def main() -> int:
    install = Path(sys.argv[1] if len(sys.argv) > 1 else "build/colcon/install")
    missing = []
    for setup_cfg in sorted(WORKSPACE.glob("*/setup.cfg")):
        pkg = setup_cfg.parent.name
        marker = install / pkg / "share" / "ament_index" / "resource_index" / "packages" / pkg
        if not marker.is_file():
            missing.append(str(marker))
        for exe in console_scripts(setup_cfg):
            path = install / pkg / "lib" / pkg / exe
            print(("ok      " if path.is_file() else "MISSING ") + str(path))
            if not path.is_file():
                missing.append(str(path))
    if missing:
        print(f"colcon install tree lacks {len(missing)} file(s)", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

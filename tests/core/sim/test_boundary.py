"""Only the hardware side imports the simulator: escher_core.sim is imported by the simulator itself,
the comms manager's package (escher_comms), the three-link world and the tests; never by the
controller, the motion manager, the estimators, escher_bringup or tools/ (robot data such as the
postures lives in escher_core.model)."""
from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
SRC = ROOT / "escher_ws" / "src"
ALLOWED = (
    SRC / "escher_core" / "escher_core" / "sim",            # the simulator's own modules
    SRC / "escher_comms",                                    # the hardware stand-in node
    SRC / "escher_core" / "escher_core" / "three_link" / "world.py",
    ROOT / "tests",
)
SIM = "escher_core.sim"


def _is_sim(module: str) -> bool:
    return module == SIM or module.startswith(SIM + ".")


def sim_imports(path: Path) -> list[str]:
    """The escher_core.sim modules `path` imports (import, from-import, importlib by name)."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            found += [a.name for a in node.names if _is_sim(a.name)]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            if _is_sim(node.module):
                found.append(node.module)
            elif node.module == "escher_core":
                found += [f"escher_core.{a.name}" for a in node.names if a.name == "sim"]
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant):
            name = getattr(node.func, "attr", getattr(node.func, "id", ""))
            if name in ("import_module", "__import__") and _is_sim(str(node.args[0].value)):
                found.append(node.args[0].value)
    return found


def python_files() -> list[Path]:
    return sorted(p for top in (SRC, ROOT / "tools", ROOT / "tests") for p in top.rglob("*.py")
                  if ".venv" not in p.parts and "build" not in p.parts)


def test_no_sim_import_outside_the_hardware_side():
    files = python_files()
    offenders = {str(p.relative_to(ROOT)): mods for p in files
                 if not any(p == a or a in p.parents for a in ALLOWED) and (mods := sim_imports(p))}
    assert not offenders, f"escher_core.sim imported outside {[str(a.relative_to(ROOT)) for a in ALLOWED]}: {offenders}"


def test_the_check_sees_the_allowed_imports():
    """Not vacuous: the scan reads the packages and finds the comms manager's and the three-link
    world's imports of the simulator (its PyBullet client and stick-slip contact)."""
    files = python_files()
    assert len(files) > 100
    comms = SRC / "escher_comms" / "escher_comms" / "comms_manager.py"
    three_link = SRC / "escher_core" / "escher_core" / "three_link" / "world.py"
    assert any(_is_sim(m) for m in sim_imports(comms))
    assert sim_imports(three_link) == ["escher_core.sim.client", "escher_core.sim.stick_slip"]


def test_the_parser_finds_every_form_of_import(tmp_path):
    src = tmp_path / "m.py"
    src.write_text("import escher_core.sim.world\nfrom escher_core.sim import world\nfrom escher_core import sim\n"
                   "import importlib\nimportlib.import_module('escher_core.sim.body')\n"
                   "from escher_core.simple import x\nimport escher_core.model\n")
    assert sim_imports(src) == ["escher_core.sim.world", "escher_core.sim", "escher_core.sim",
                                "escher_core.sim.body"]

"""The contacts file of `escher support-region --contacts FILE.yaml`.

    mass: 77.0                         # kg
    contacts:
      - name: left_foot                # unique; ESCHER's contacts use escher_core.model.names
        position: [-0.11, 0.10, 0.0]   # m, contact frame origin (world)
        rpy: [0.0, 0.0, 0.0]           # rad, contact frame (z = the normal, into the robot)
        half_extents: [0.11, 0.06]     # m, rectangle along the frame's x and y; [0, 0]: a point
        mu: 0.8                        # friction coefficient (>= 0)
        max_normal_force: null         # N (> 0), or null for no limit

Every error is a ContactFileError (a ValueError) whose message is one line naming the file, the
entry and what is accepted.
"""
from __future__ import annotations

from pathlib import Path

import yaml

from escher_core.support.contacts import SupportContact, check_contacts, check_mass

KEYS = ("name", "position", "rpy", "half_extents", "mu", "max_normal_force")


class ContactFileError(ValueError):
    """A contacts file that cannot be used (one-line message)."""


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def parse_contacts(data, source: str = "contacts") -> tuple[float, list[SupportContact]]:
    """(mass kg, contacts) from the file's parsed YAML; ContactFileError naming what is wrong."""
    def fail(msg):
        raise ContactFileError(_one_line(f"{source}: {msg}"))

    if not isinstance(data, dict):
        fail(f"must be a mapping with keys mass and contacts, got {type(data).__name__}")
    unknown = sorted(set(data) - {"mass", "contacts"})
    if unknown:
        fail(f"unknown top-level key(s) {', '.join(map(str, unknown))}; accepted: mass, contacts")
    for key in ("mass", "contacts"):
        if key not in data:
            fail(f"missing key {key!r} (mass in kg, contacts a list)")
    try:
        mass = check_mass(data["mass"])
    except ValueError as err:
        fail(err)
    entries = data["contacts"]
    if not isinstance(entries, list) or not entries:
        fail("contacts must be a non-empty list of contacts")
    contacts = []
    for i, e in enumerate(entries):
        where = f"contacts[{i}]"
        if not isinstance(e, dict):
            fail(f"{where} must be a mapping with keys {', '.join(KEYS)}")
        where += f" ({e['name']})" if isinstance(e.get("name"), str) else ""
        missing = [k for k in KEYS if k not in e]
        if missing:
            fail(f"{where}: missing key(s) {', '.join(missing)} (max_normal_force may be null)")
        extra = sorted(set(map(str, e)) - set(KEYS))
        if extra:
            fail(f"{where}: unknown key(s) {', '.join(extra)}; accepted: {', '.join(KEYS)}")
        try:
            contacts.append(SupportContact.from_rpy(e["name"], e["position"], e["rpy"],
                                                    e["half_extents"], e["mu"], e["max_normal_force"]))
        except ValueError as err:
            fail(f"{where}: {err}")
    try:
        check_contacts(contacts)
    except ValueError as err:
        fail(err)
    return mass, contacts


def load_contacts(path: str | Path) -> tuple[float, list[SupportContact]]:
    """Read and check a contacts file (format in the module docstring)."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise ContactFileError(_one_line(f"{path}: cannot read the contacts file: {err.strerror}")) from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        at = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
        problem = getattr(err, "problem", None) or err
        raise ContactFileError(_one_line(f"{path}: not valid YAML{at}: {problem}")) from None
    return parse_contacts(data, str(path))


def dump_contacts(mass: float, contacts) -> dict:
    """The file's form of a contact set (rpy from the rotation), for writing examples."""
    from scipy.spatial.transform import Rotation
    return {"mass": float(mass), "contacts": [
        {"name": c.name, "position": [float(v) for v in c.position],
         "rpy": [float(v) for v in Rotation.from_matrix(c.rotation).as_euler("xyz")],
         "half_extents": list(c.half_extents), "mu": c.mu, "max_normal_force": c.max_normal_force}
        for c in contacts]}

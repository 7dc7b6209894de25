"""Model error: a copy of the robot URDF with its link masses and centres of mass perturbed.

    path, error = perturbed_urdf(paths.robot_description("escher.urdf"), ModelErrorSpec(0.03, 0.005), seed)
    world = EscherWorld("box", urdf=path)   # the simulated robot; the nodes keep the nominal URDF

Each link with an <inertial> gets mass m (1 + e_m), its inertia tensor scaled by (1 + e_m), and its
inertial origin moved by e_c (3,), with e_m ~ N(0, mass_std) and e_c ~ N(0, com_std) per axis,
both clipped at 2 std (no link loses a third of its mass). Drawn in the URDF's link order from
numpy's Generator(seed): the same seed gives the same robot. Only the inertial parameters change:
kinematics, joint limits and collision shapes stay nominal. PyBullet cannot move a loaded link's
inertial frame (changeDynamics sets mass and the principal inertia only), so the copy is loaded
instead, with URDF_USE_INERTIA_FROM_FILE as the world always does.
"""
from __future__ import annotations

import hashlib
import os
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from escher_core.sim.hardware.profile import ModelErrorSpec

_INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


@dataclass(frozen=True)
class ModelError:
    """What was changed: per link (name -> (mass factor, CoM shift m (3,))), total masses (kg)."""

    links: dict
    nominal_mass: float
    perturbed_mass: float


def _floats(text: str | None, n: int) -> np.ndarray:
    v = np.array([float(s) for s in (text or " ".join(["0"] * n)).split()])
    if v.shape != (n,):
        raise ValueError(f"expected {n} numbers, got {text!r}")
    return v


def perturb_tree(root: ET.Element, spec: ModelErrorSpec, seed: int) -> ModelError:
    """Perturb the <inertial> of every link of the parsed URDF `root` in place."""
    rng = np.random.default_rng(seed)
    links, m0, m1 = {}, 0.0, 0.0
    for link in root.iter("link"):
        inertial = link.find("inertial")
        if inertial is None or inertial.find("mass") is None:
            continue
        mass_el = inertial.find("mass")
        mass = float(mass_el.get("value"))
        e_m = float(np.clip(rng.normal(0.0, spec.mass_std), -2 * spec.mass_std, 2 * spec.mass_std))
        e_c = np.clip(rng.normal(0.0, spec.com_std, 3), -2 * spec.com_std, 2 * spec.com_std)
        mass_el.set("value", repr(mass * (1.0 + e_m)))
        inertia = inertial.find("inertia")
        if inertia is not None:
            for k in _INERTIA:
                if inertia.get(k) is not None:
                    inertia.set(k, repr(float(inertia.get(k)) * (1.0 + e_m)))
        origin = inertial.find("origin")
        if origin is None:
            origin = ET.SubElement(inertial, "origin", {"xyz": "0 0 0", "rpy": "0 0 0"})
        xyz = _floats(origin.get("xyz"), 3) + e_c
        origin.set("xyz", " ".join(repr(float(x)) for x in xyz))
        links[link.get("name")] = (1.0 + e_m, e_c)
        m0 += mass
        m1 += mass * (1.0 + e_m)
    return ModelError(links, m0, m1)


def perturbed_urdf(urdf: str | Path, spec: ModelErrorSpec, seed: int,
                   folder: str | Path | None = None) -> tuple[Path, ModelError]:
    """Write the perturbed copy of `urdf` (into `folder`, default a folder in the system temp
    directory, the file named by a hash of input, spec and seed) and return (its path, the error)."""
    urdf = Path(urdf)
    if not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"model error seed must be an integer >= 0, got {seed!r}")
    text = urdf.read_text()
    root = ET.fromstring(text)
    error = perturb_tree(root, spec, int(seed))
    key = hashlib.sha1(f"{text}|{spec.mass_std!r}|{spec.com_std!r}|{int(seed)}".encode()).hexdigest()[:16]
    out_dir = Path(folder) if folder is not None else Path(tempfile.gettempdir()) / "escher_model_error"
    out_dir.mkdir(parents=True, exist_ok=True)
    out = out_dir / f"{urdf.stem}_{key}.urdf"
    if not out.is_file():
        tmp = out.with_suffix(f".{os.getpid()}.tmp")
        ET.ElementTree(root).write(tmp, encoding="unicode", xml_declaration=True)
        tmp.replace(out)           # atomic: concurrent runs never read a half-written file
    return out, error

"""The visual boxes of a URDF (ESCHER's links are boxes): what the live view draws per link.
Lengths in m; colours from the URDF's materials (RGB 0-255)."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from escher_core.model.kinematic_tree import rpy_to_quat

DEFAULT_COLOR = (150, 150, 150)


@dataclass(frozen=True)
class BoxVisual:
    link: str
    size: tuple[float, float, float]     # m
    xyz: np.ndarray                      # m, origin in the link
    quat: np.ndarray                     # (x, y, z, w)
    color: tuple[int, int, int]


def _floats(text: str | None, default: str) -> np.ndarray:
    return np.array([float(x) for x in (text or default).split()])


def _rgb(rgba: str) -> tuple[int, int, int]:
    r, g, b = (float(x) for x in rgba.split()[:3])
    return int(round(255 * r)), int(round(255 * g)), int(round(255 * b))


def box_visuals(urdf_text: str) -> list[BoxVisual]:
    """Every <visual> with a <box> geometry, in link order (other geometries are not drawn)."""
    root = ET.fromstring(urdf_text)
    materials = {m.get("name"): _rgb(m.find("color").get("rgba")) for m in root.findall("material")
                 if m.find("color") is not None}
    out = []
    for link in root.iter("link"):
        for visual in link.findall("visual"):
            box = visual.find("geometry/box")
            if box is None:
                continue
            origin = visual.find("origin")
            material = visual.find("material")
            color = DEFAULT_COLOR
            if material is not None:
                inline = material.find("color")
                color = _rgb(inline.get("rgba")) if inline is not None else materials.get(material.get("name"),
                                                                                           DEFAULT_COLOR)
            out.append(BoxVisual(link.get("name"), tuple(_floats(box.get("size"), "0 0 0")),
                                 _floats(origin.get("xyz") if origin is not None else None, "0 0 0"),
                                 rpy_to_quat(_floats(origin.get("rpy") if origin is not None else None, "0 0 0")),
                                 color))
    return out

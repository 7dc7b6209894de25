"""The rosbags type store used for ESCHER bags: ROS 2 Jazzy types plus escher_interfaces.

The project's own message types are parsed from the `.msg` files of the escher_interfaces
package: `<prefix>/share/escher_interfaces/msg` of the installed package first (the ament index's,
then this interpreter's prefix: the definitions the compiled typesupport was generated from, so a
recorder writes schemas that match the bytes), else the source tree. Reading a bag prefers the schemas the bag itself carries.
"""
from __future__ import annotations

import sys
from functools import lru_cache
from pathlib import Path

from rosbags.typesys import Stores, get_typestore, get_types_from_msg
from rosbags.typesys.store import Typestore

from escher_core.paths import package_share, source_root
from escher_core.bag.errors import BagError

INTERFACES_PACKAGE = "escher_interfaces"


def interface_msg_dir() -> Path:
    """The folder holding escher_interfaces' `.msg` files (the install first, then the source)."""
    shares = [package_share(INTERFACES_PACKAGE), Path(sys.prefix) / "share" / INTERFACES_PACKAGE]
    candidates = [share / "msg" for share in shares if share is not None]
    if source_root() is not None:
        candidates.append(source_root() / "escher_ws" / "src" / INTERFACES_PACKAGE / "msg")
    for folder in candidates:
        if folder.is_dir() and any(folder.glob("*.msg")):
            return folder
    raise BagError(
        "cannot find the escher_interfaces .msg files; looked in: "
        + ", ".join(str(c) for c in candidates))


def normalize_msgtype(name: str) -> str:
    """'pkg/Type' or 'pkg/msg/Type' -> 'pkg/msg/Type'; anything else is rejected."""
    parts = name.strip().split("/")
    if len(parts) == 2 and all(parts):
        return f"{parts[0]}/msg/{parts[1]}"
    if len(parts) == 3 and parts[1] == "msg" and parts[0] and parts[2]:
        return name.strip()
    raise BagError(f"message type {name!r} is not of the form 'pkg/Type' or 'pkg/msg/Type'")


def escher_typestore(bag_types: dict | None = None) -> Typestore:
    """A fresh type store: Stores.ROS2_JAZZY plus every escher_interfaces/msg type; bag_types
    (parsed from a bag's schemas) replace the .msg definitions of the same names."""
    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for path in sorted(interface_msg_dir().glob("*.msg")):
        types.update(get_types_from_msg(path.read_text(), f"{INTERFACES_PACKAGE}/msg/{path.stem}"))
    types.update(bag_types or {})
    store.register({k: v for k, v in types.items() if k not in store.fielddefs})
    return store


@lru_cache(maxsize=1)
def _base_type_names() -> frozenset[str]:
    return frozenset(get_typestore(Stores.ROS2_JAZZY).fielddefs)


def is_base_type(msgtype: str) -> bool:
    """True for a type of the ROS 2 Jazzy store (std, geometry, sensor, nav, ... msgs)."""
    return msgtype in _base_type_names()


def types_from_schema(msgtype: str, msgdef: str) -> dict:
    """Types a bag carries as ros2msg text (the type concatenated with its dependencies)."""
    return get_types_from_msg(msgdef, msgtype)

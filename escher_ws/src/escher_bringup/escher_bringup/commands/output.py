"""What the commands print: strict JSON (a non-finite number is null, never NaN) and errors, which
a command run with --json also gives as one JSON object on stdout."""
from __future__ import annotations

import json
import math
import sys
from collections.abc import Mapping


def strict(value):
    """`value` with every non-finite float (nan, inf) replaced by None, through dicts and lists."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, Mapping):
        return {k: strict(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [strict(v) for v in value]
    if hasattr(value, "item") and callable(value.item):   # a numpy scalar
        return strict(value.item())
    return value


def dumps(value, **kwargs) -> str:
    """Strict JSON of `value` (json.dumps with allow_nan=False after strict())."""
    return json.dumps(strict(value), allow_nan=False, **kwargs)


def error(args, command: str, message: str, status: int = 1) -> int:
    """One line `escher <command>: <message>` on stderr and, with --json, {"success": false,
    "error": message} on stdout; returns `status`."""
    print(f"escher {command}: {message}", file=sys.stderr)
    if getattr(args, "json", False):
        print(dumps({"success": False, "error": message}))
    return status

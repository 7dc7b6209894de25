"""What the commands print: strict JSON (a non-finite number is null, never NaN) and errors, which
a command run with --json also gives as one JSON object on stdout."""
from __future__ import annotations

import argparse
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
    if hasattr(value, "tolist") and callable(value.tolist):   # a numpy scalar or array
        return strict(value.tolist())
    return value


def dumps(value, **kwargs) -> str:
    """Strict JSON of `value` (json.dumps with allow_nan=False after strict())."""
    return json.dumps(strict(value), allow_nan=False, **kwargs)


def error(args, command: str, message: str, status: int = 1) -> int:
    """One line `escher <command>: <message>` on stderr and, with --json, {"success": false,
    "error": message} on stdout; returns `status`."""
    print(f"escher {command}: {message}", file=sys.stderr)
    json_error(args, message)
    return status


def json_error(args, message: str) -> None:
    """With --json (args.json true), {"success": false, "error": message} on stdout."""
    if getattr(args, "json", False):
        print(dumps({"success": False, "error": message}), flush=True)


class ArgumentParser(argparse.ArgumentParser):
    """argparse's parser whose usage errors, when the command line asks for --json, also print
    {"success": false, "error": ...} on stdout (the usage and message still go to stderr, exit 2).
    Its sub-command parsers are of this class too (argparse makes them of the parent's class);
    `escher_bringup.cli.main` sets json_requested from the command line before parsing it."""

    json_requested = False

    def error(self, message: str):
        if ArgumentParser.json_requested:
            print(dumps({"success": False, "error": f"{self.prog}: {message}"}), flush=True)
        super().error(message)

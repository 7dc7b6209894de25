"""argparse value checks shared by the sub-commands: the message names the argument and what is accepted."""
from __future__ import annotations

import argparse
import math


def finite_positive(name: str):
    """An argparse `type` accepting a finite number > 0."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got '{text}'") from None
        if not math.isfinite(value) or value <= 0:
            raise argparse.ArgumentTypeError(f"{name} must be finite and > 0, got {text}")
        return value

    return parse


def finite_nonnegative(name: str):
    """An argparse `type` accepting a finite number >= 0."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got '{text}'") from None
        if not math.isfinite(value) or value < 0:
            raise argparse.ArgumentTypeError(f"{name} must be finite and >= 0, got {text}")
        return value

    return parse
